# Snapshot-test scene: tests/data/small.db with the explorer's widget panels shown, and a
# three-frame camera orbit. Used by tests/plot/figures_gl_test.cpp (SceneGl.*).
results: ../../data/small.db
map: ../../../assets/maps/forest_gen_forest0.bt
width: 480
height: 270
title: small.db
steps:
  - set: {Trial/Space: SE3, Trial/Problem: 1, Trial/GroundTruth: true, Layers/UI: true,
          View/Camera/Mode: orbit, View/Camera/Pitch: 50, View/CutZ: 2}
  - snapshot: small_ui.png
  - set: {Layers/UI: false}
  - animate: {widget: View/Camera/Yaw, from: -60, to: 0, frames: 3, out: "orbit/%04d.png"}
