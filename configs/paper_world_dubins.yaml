# paper_world_dubins.yaml: the paper's protocol in the DUBINS state space (section IV of
# ../shared/reference/paper.tex) in a world of the paper's own kind and size, with no scaling:
# 200 x 100 m, start and goal at least 85 m apart, the paper's 1.5 x 1.5 x 0.5 m box.
# All 16 optimizing planners, 1 s per run, 25 problems, 4 runs per planner per problem, a 10 s
# RRT* solvability check and a 500 s RRT* ground truth per problem (~4 h on 2 cores; lower
# epochs / batch_size / ground_truth.time for a reduced run).
#
# The world (assets/maps/paper_world.bt, 0.4 MB) was written by
#   voxbench world --seed 1 --size 204x104 --resolution 0.2 --out assets/maps/paper_world.bt
# (2 m wider on each side than the bounds, so that the box at their edge stands on ground);
# uneven ground with ramped platforms, houses, lamp posts, rows of plants and trees.
# The box stands on the ground (ground_model: terrain), tilted with its slope.
octomap_file: ../assets/maps/paper_world.bt
results_output_file: ../results/paper_world_dubins.db
seed: 1

selected_state_space: DUBINS
selected_planners: [PRMstar, LazyPRMstar, RRTstar, RRTsharp, RRTXstatic, InformedRRTstar,
                    BITstar, ABITstar, AITstar, LBTRRT, SST, SPARS, SPARStwo, FMT, CForest,
                    AnytimePathShortening]

planner_timeout: 1.0
interpolation_parameter: 120
octomap_voxel_size: 0.2
epochs: 25
batch_size: 4
solvability_check: {planner: RRTstar, time: 10.0}
ground_truth: {planner: RRTstar, time: 500.0}
parallel_instances: 8          # RRT* instances inside CForest and APS, as in the paper

state_space_boundries:
  minx: -100.0
  maxx: 100.0
  miny: -50.0
  maxy: 50.0
  minz: -1.5
  maxz: 4.0
  minyaw: -3.14
  maxyaw: 3.14
robot_body_dimens: {x: 1.5, y: 1.5, z: 0.5}
min_turning_radius: 1.5
goal_tolerance: 0.2
min_euclidean_dist_start_to_goal: 85.0
motion_check_resolution: 0.2
max_memory: 4096
collision_checker: voxel
isolation: process
ground_model: terrain
terrain: {clearance: 0.2, max_slope: 20, max_step: 0.3, ground_band: 0.5}
