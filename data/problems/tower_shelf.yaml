# A tower under a shelf (in the spirit of the platform-independent TAMP benchmarks' Blocksworld
# with a ceiling): cup1 stands on the tray under a shelf board, and cup2 is to be piled on it.
# Symbolically, stacking cup2 where cup1 stands takes two actions; geometrically the board
# leaves room for one cup only, so those plans collide and the loop must reject them and take
# cup1 out from under the shelf first (with a side grasp: a hand above the cup does not fit
# under the board either). `ctamp plan --scene tower_shelf`.
# Format: docs/formats/scene.md, goals: docs/planning.md. Units: metres, radians.
name: tower_shelf
bodies:
  table:
    size: [0.70, 1.60, 0.05]
    position: [0.80, 0.00, 0.775]
  tray:
    size: [0.30, 0.40, 0.02]
    position: [0.70, -0.30, 0.81]
  shelf:
    size: [0.20, 0.40, 0.02]
    position: [0.78, -0.30, 0.975]
locations:
  table:
    body: table
    position: [0.80, 0.00]
    size: [0.62, 1.52]
  tray:
    body: tray
    position: [0.70, -0.30]
    size: [0.24, 0.34]
objects:
  cup1:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    stackable: true
    stack_height: 0.07
    stack_same_orientation: true
    location: tray
    orientation: Oz1
    pose: {x: 0.76, y: -0.30, yaw_deg: 0}
  cup2:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    stackable: true
    stack_height: 0.07
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.60, y: 0.05, yaw_deg: 0}
goal:
  - {object: cup2, on: cup1}
