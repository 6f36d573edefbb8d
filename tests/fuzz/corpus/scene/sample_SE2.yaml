# The paper's "sample result" figure for SE2: every planner's path of one problem of the quick
# database (configs/quick.yaml; make it with `voxbench run configs/quick.yaml`, which writes
# results/quick.db), over the map, with start/goal boxes and the legend; no widget panels.
#   voxbench scene configs/scenes/sample_SE2.yaml --out figures/
results: ../../results/quick.db
width: 1600
height: 900
title: "Sample result of the optimizing planners in SE2 (quick.db)"
steps:
  - set: {Trial/Space: SE2, Trial/Problem: 0, Trial/Run: -1, View/Camera/Mode: fit,
          View/Camera/Yaw: -60, View/Camera/Pitch: 55, View/CutZ: 2, Layers/UI: false}
  - snapshot: sample_SE2.png
