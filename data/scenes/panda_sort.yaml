# Sorting with two Panda-like arms (data/robots/panda_dual, robot_profile.md "Bringing your
# own robot"): three cups in the middle of the table, the left arm puts two of them on the
# rack at its side, the right arm one on the tray at its side. Run it with
#   ctamp solve --scene panda_sort --sequence panda_sort --robot data/robots/panda_dual/panda_dual.urdf
# The arms start in the Panda's "ready" pose (joint 4 of a Panda cannot be at 0).
# Format: docs/formats/scene.md. Units: metres, radians.
name: panda_sort
bodies:
  table:
    size: [0.60, 1.40, 0.05]
    position: [0.75, 0.00, 0.775]
  rack:
    size: [0.24, 0.30, 0.04]
    position: [0.70, 0.45, 0.82]
  tray:
    size: [0.24, 0.30, 0.02]
    position: [0.70, -0.45, 0.81]
locations:
  table:
    body: table
    position: [0.75, 0.00]
    size: [0.60, 1.40]
  rack:
    body: rack
    position: [0.70, 0.45]
    size: [0.20, 0.26]
  tray:
    body: tray
    position: [0.70, -0.45]
    size: [0.20, 0.26]
objects:
  cup1:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: 0.12, yaw_deg: 0}
  cup2:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.66, y: -0.08, yaw_deg: 30}
  cup3:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.56, y: 0.02, yaw_deg: -45}
initial_q:
  left: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
  right: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
