# The introduction's example (§I, §VIII Exp. 2): stack three cups in the stack area, far left on
# the table, all upright with the same orientation (the cups have handles): cup1 in the area,
# cup2 on cup1, cup3 on cup2. The task planner chooses arms and grasps; only some placements,
# grasps and orders are kinematically possible (the left arm stacks near full extension).
# The scene is data/scenes/stacking.yaml. `ctamp plan --scene stack_three`.
# Format: docs/formats/scene.md, goals: docs/planning.md. Units: metres, radians.
name: stack_three
bodies:
  table:
    size: [0.70, 1.60, 0.05]
    position: [0.80, 0.00, 0.775]
  tray:
    size: [0.30, 0.40, 0.02]
    position: [0.70, -0.45, 0.81]
locations:
  table:
    body: table
    position: [0.80, 0.00]
    size: [0.62, 1.52]
  stack_area:
    body: table
    position: [0.95, 0.25]
    size: [0.20, 0.40]
  tray:
    body: tray
    position: [0.70, -0.45]
    size: [0.24, 0.34]
objects:
  cup1:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.10, epsilon: 0.01}
      side: {delta: 0.08, epsilon: 0.05}
    stackable: true
    stack_height: 0.07
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.70, y: 0.30, yaw_deg: 0}
  cup2:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.10, epsilon: 0.01}
      side: {delta: 0.08, epsilon: 0.05}
    stackable: true
    stack_height: 0.07
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: 0.16, yaw_deg: 60}
  cup3:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.10, epsilon: 0.01}
      side: {delta: 0.08, epsilon: 0.05}
    stackable: true
    stack_height: 0.07
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.56, y: 0.02, yaw_deg: -30}
goal:
  - {object: cup1, on: stack_area, orientation: Oz1}
  - {object: cup2, on: cup1}
  - {object: cup3, on: cup2}
