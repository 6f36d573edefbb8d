# quick.yaml: a fast smoke run of the whole protocol: all 16 planners of the paper's Table I in
# all four state spaces, into one results database. Small counts and short times (about two
# minutes on 2 cores); use configs/paper_*.yaml for the paper's protocol.
#
# Map: the paper authors' own outdoor map (vox_nav botanbot, a tomato field: eight rows of
# plants, 0.1 m voxels). The box is a small ground robot at a fixed height that hits the plants,
# so paths must go around the rows rather than over them.
octomap_file: ../assets/maps/vox_nav_botanbot_f.bt
results_output_file: ../results/quick.db
seed: 2026

state_spaces: [SE2, SE3, DUBINS, REEDS]
selected_planners: [PRMstar, LazyPRMstar, RRTstar, RRTsharp, RRTXstatic, InformedRRTstar,
                    BITstar, ABITstar, AITstar, LBTRRT, SST, SPARS, SPARStwo, FMT, CForest,
                    AnytimePathShortening]

planner_timeout: 0.5          # s per run (paper: 1.0)
interpolation_parameter: 120  # states of the interpolated path (paper: 120)
epochs: 2                     # problems per state space (paper: 25)
batch_size: 1                 # runs per planner per problem (paper: 4)
solvability_check: {planner: RRTstar, time: 2.0}   # paper: RRT*, 10 s
ground_truth: {method: shortcut, planner: InformedRRTstar, time: 4.0, runs: 1}  # paper: RRT*, 500 s
parallel_instances: 2         # RRT* instances inside CForest / APS (paper: 8; 2 cores here)

# The field spans about x -14..26, y -28..4 m; the plant rows lie at x 2..14, y -22..2.
state_space_boundries:
  minx: -12.0
  maxx: 24.0
  miny: -26.0
  maxy: 3.0
  minz: 0.35
  maxz: 1.2
  minyaw: -3.14159
  maxyaw: 3.14159
robot_z: 0.45                 # box centre height in SE2/DUBINS/REEDS: the box spans 0.2..0.7 m
robot_body_dimens: {x: 1.0, y: 0.7, z: 0.5}   # a Husky-sized robot (paper: 1.5 x 1.5 x 0.5)
min_turning_radius: 1.5       # m (paper: 1.5)
goal_tolerance: 0.2           # paper: 0.2
min_euclidean_dist_start_to_goal: 20.0        # m (paper: 85 m on a 200 x 100 m map)
motion_check_resolution: 0.1  # m: the map's voxel size
max_memory: 4096              # MB per run (paper: 4096)
collision_checker: voxel        # exact (the same answers as FCL), and much faster
isolation: process
