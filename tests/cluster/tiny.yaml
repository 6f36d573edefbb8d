# The cluster test's benchmark: small enough that 4 shards run in seconds on one node.
octomap_file: ../../assets/maps/forest_gen_forest0.bt
results_output_file: results.db
seed: 11
state_spaces: [SE2, DUBINS]
selected_planners: [RRTstar, BITstar, PRMstar]
planner_timeout: 0.2
interpolation_parameter: 30
epochs: 2
batch_size: 2
solvability_check: {planner: RRTstar, time: 1.0}
ground_truth: {planner: RRTstar, time: 0.5}
state_space_boundries: {minx: -4.5, maxx: 4.5, miny: -4.5, maxy: 4.5, minz: 0.4, maxz: 1.5, minyaw: -3.14159, maxyaw: 3.14159}
robot_z: 0.6
min_turning_radius: 1.0
robot_body_dimens: {x: 0.6, y: 0.4, z: 0.3}
min_euclidean_dist_start_to_goal: 6.0
motion_check_resolution: 0.1
