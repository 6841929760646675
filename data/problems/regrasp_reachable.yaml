# §III-B, second variant: cup1 is already upside down (Oz2) and the tray is within the left
# arm's reach (moved to the middle of the table): two actions suffice, pick by the bottom (now
# on top) and place. `ctamp plan --scene regrasp_reachable`. Format: docs/formats/scene.md,
# goals: docs/planning.md.
name: regrasp_reachable
bodies:
  table:
    size: [0.70, 1.60, 0.05]
    position: [0.80, 0.00, 0.775]
  tray:
    size: [0.30, 0.40, 0.02]
    position: [0.70, 0.00, 0.81]
locations:
  table:
    body: table
    position: [0.80, 0.00]
    size: [0.62, 1.52]
  tray:
    body: tray
    position: [0.70, 0.00]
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
    pose: {x: 0.58, y: 0.30, yaw_deg: 0}
goal:
  - {object: cup1, on: tray, orientation: Oz2}
