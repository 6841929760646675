# §III-B, first variant: cup1 is already upside down (Oz2), far on the left of the table, and the
# tray on the right (-y) side is out of the left arm's reach. The paper's plan uses the table as
# a temporary location: the left arm picks the cup by its bottom (now on top), puts it down in
# the middle, moves away, and the right arm takes it to the tray. `ctamp plan --scene
# regrasp_upside_down`. Format: docs/formats/scene.md, goals: docs/planning.md.
name: regrasp_upside_down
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
    orientation: Oz2
    pose: {x: 0.58, y: 0.45, yaw_deg: 0}
goal:
  - {object: cup1, on: tray, orientation: Oz2}
