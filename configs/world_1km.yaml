# world_1km.yaml: a 1000 x 1000 m world at 0.2 m (the size the paper left out for memory), with
# start and goal at least 500 m apart, the box on the ground (ground_model: terrain).
# The world is generated, not shipped (about 20 MB):
#   voxbench world --seed 1 --size 1000x1000 --resolution 0.2 --out results/world_1km.bt
# then: voxbench run configs/world_1km.yaml --out results/world_1km.db
# A short run: one problem, one planner, one run; raise epochs / batch_size / the times for more.
octomap_file: ../results/world_1km.bt
results_output_file: ../results/world_1km.db
seed: 1

selected_state_space: SE2
selected_planners: [RRTstar]

planner_timeout: 5.0
interpolation_parameter: 120
octomap_voxel_size: 0.2
epochs: 1
batch_size: 1
solvability_check: {planner: RRTstar, time: 30.0}
ground_truth: {planner: RRTstar, time: 60.0}
parallel_instances: 2

state_space_bounds:
  minx: -495.0
  maxx: 495.0
  miny: -495.0
  maxy: 495.0
  minz: -1.5
  maxz: 4.0
  minyaw: -3.14
  maxyaw: 3.14
robot_body_dimens: {x: 1.5, y: 1.5, z: 0.5}
min_turning_radius: 1.5
goal_tolerance: 0.5
min_euclidean_dist_start_to_goal: 500.0
motion_check_resolution: 0.2
max_memory: 2048
collision_checker: voxel          # built from the .bt's leaves, no OcTree held (docs/benchmarks.md)
isolation: process
ground_model: terrain
terrain: {clearance: 0.2, max_slope: 20, max_step: 0.3, ground_band: 0.5}
