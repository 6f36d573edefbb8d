# A replay of quick.db's SE2 problem 0, first run: the explorer with its widget panels, then
# a 60-frame animation of the robot boxes moving along each path by arc length.
#   voxbench scene configs/scenes/replay_SE2.yaml --out replay/
results: ../../results/quick.db
width: 1600
height: 900
steps:
  - set: {Trial/Space: SE2, Trial/Problem: 0, Trial/Run: 0, Trial/GroundTruth: true,
          View/CutZ: 2, Layers/UI: true, Replay/Robot: true, Replay/Time: 0.5}
  - snapshot: replay_SE2_ui.png
  - set: {Layers/UI: false}
  - animate: {widget: Replay/Time, from: 0, to: 1, frames: 60, out: "frames/%04d.png"}
