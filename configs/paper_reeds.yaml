# paper_reeds.yaml: the paper's protocol in the REEDS state space (section IV of
# ../shared/reference/paper.tex): all 16 optimizing planners, 1 s per run, 25 problems, 4 runs per
# planner per problem, a 10 s RRT* solvability check (it stops at its first path) and a ground
# truth per problem: a 30 s `shortcut` search where the paper ran RRT* for 500 s (whose 25 x 500 s
# were most of its ~4 h; `{method: planner, planner: RRTstar, time: 500}` restores it). With
# --jobs 2, about 25 x 30 / 2 s of ground truth plus 25 x 4 x 16 x 1 / 2 s of runs: scripts/paper-protocol.
# For a reduced run: voxbench run configs/paper_reeds.yaml --out results/paper_reeds.db, after lowering
# epochs / batch_size / ground_truth.time here (or copy this file).
#
# Map scaling: the paper's world is 200 x 100 m with start/goal at least 85 m apart. The bundled map
# (the paper authors' own vox_nav botanbot field) has about 36 x 29 m of ground around eight rows of
# plants, so the bounds shrink to that area and the distance to 20 m (the paper's 85 m is 0.43 of
# its width; 20 m is 0.56 of ours, so that start and goal usually lie on opposite sides of rows).
# The box is a Husky-sized robot at a fixed height that hits the plants; the paper's 1.5 x 1.5 m box
# does not fit between these rows.
octomap_file: ../assets/maps/vox_nav_botanbot_f.bt
results_output_file: ../results/paper_reeds.db
seed: 1

selected_state_space: REEDS
selected_planners: [PRMstar, LazyPRMstar, RRTstar, RRTsharp, RRTXstatic, InformedRRTstar,
                    BITstar, ABITstar, AITstar, LBTRRT, SST, SPARS, SPARStwo, FMT, CForest,
                    AnytimePathShortening]

planner_timeout: 1.0
interpolation_parameter: 120
octomap_voxel_size: 0.1
epochs: 25
batch_size: 4
solvability_check: {planner: RRTstar, time: 10.0}
ground_truth: {method: shortcut, planner: InformedRRTstar, time: 30.0, runs: 3}
parallel_instances: 8          # RRT* instances inside CForest and APS, as in the paper

state_space_boundries:
  minx: -12.0
  maxx: 24.0
  miny: -26.0
  maxy: 3.0
  minz: 0.35
  maxz: 1.2
  minyaw: -3.14
  maxyaw: 3.14
robot_z: 0.45
robot_body_dimens: {x: 1.0, y: 0.7, z: 0.5}
min_turning_radius: 1.5
goal_tolerance: 0.2
min_euclidean_dist_start_to_goal: 20.0
motion_check_resolution: 0.1
max_memory: 4096
collision_checker: fcl          # the paper's checker; voxel gives the same answers faster
isolation: process
