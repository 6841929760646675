# §III-B: put cup1, upright on the table, upside down (Oz2) on the tray, which lies on the right
# (-y) side of the table out of the left arm's reach. The cup is held from the top or the bottom
# only (no side grasp, as in Fig. 3), so no single pick and place can turn it over: the plan
# needs a regrasp, in the air (Fig. 3) or on the table. `ctamp plan --scene regrasp_tray`.
# The scene is data/scenes/regrasp.yaml without cup1's side grasp; the goal is the last section.
# Format: docs/formats/scene.md, goals: docs/planning.md. Units: metres, radians.
name: regrasp_tray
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
      top: {delta: 0.08, epsilon: 0.01}
      bottom: {delta: 0.03, epsilon: 0.01}
    stackable: true
    stack_height: 0.025
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.58, y: 0.20, yaw_deg: 0}
goal:
  - {object: cup1, on: tray, orientation: Oz2}
