# Two-arm pick-and-place for the UR-like dual arm (data/robots/ur_dual, 6-DoF arms): the left
# arm puts cup1 into the dish rack, the right arm puts cup2 onto the tray. The table, rack and
# tray are those of pick_place.yaml. Run with
#   ctamp solve --scene ur_bimanual --sequence ur_bimanual --robot data/robots/ur_dual/ur_dual.urdf
# Format: docs/formats/scene.md. Units: metres, radians.
name: ur_bimanual
bodies:
  table:
    size: [0.70, 1.60, 0.05]
    position: [0.80, 0.00, 0.775]
  rack:
    size: [0.30, 0.36, 0.04]
    position: [0.90, 0.48, 0.82]
  tray:
    size: [0.30, 0.40, 0.02]
    position: [0.70, -0.45, 0.81]
locations:
  table:
    body: table
    position: [0.80, 0.00]
    size: [0.70, 1.60]
  rack:
    body: rack
    position: [0.90, 0.48]
    size: [0.24, 0.30]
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
      side: {delta: 0.05, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: 0.18, yaw_deg: 0}
  cup2:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: -0.18, yaw_deg: 20}
# Six angles per arm (shoulder pan, shoulder lift, elbow, wrist 1-3): both arms raised and
# bent, clear of the table.
initial_q:
  left: [0, -1.2, 1.6, -0.4, 1.57, 0]
  right: [0, -1.2, -1.6, 0.4, -1.57, 0]
