# Regrasp (§III-A, Fig. 3): the left hand picks the upright cup from the top and holds it in
# the air; the right hand takes it over by its bottom and puts it upside down on the tray,
# which lies on the right (-y) side of the table. Sequence: data/sequences/regrasp_fig3.txt.
# Format: docs/formats/scene.md. Units: metres, radians.
name: regrasp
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
      side: {delta: 0.05, epsilon: 0.05}
      bottom: {delta: 0.03, epsilon: 0.01}
    stackable: true
    stack_height: 0.025
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.58, y: 0.20, yaw_deg: 0}
