# Filling a glass (§VIII, Experiment 3, Fig. 13): the left arm picks the glass and places it
# on the table; the right arm picks the bottle, holds it upright beside the glass and pours
# by turning the TCP 90 degrees about the world x axis. Format: docs/formats/scene.md.
# Units: metres, radians.
name: fill_glass
bodies:
  table:
    size: [0.70, 1.60, 0.05]
    position: [0.80, 0.00, 0.775]
locations:
  table:
    body: table
    position: [0.80, 0.00]
    size: [0.62, 1.52]
objects:
  glass:
    kind: glass
    radius: 0.035
    height: 0.12
    grasps:
      top: {delta: 0.11, epsilon: 0.01}
      side: {delta: 0.07, epsilon: 0.045}
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: 0.30, yaw_deg: 0}
  bottle:
    kind: bottle
    radius: 0.04
    height: 0.28
    grasps:
      side: {delta: 0.12, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: -0.32, yaw_deg: 0}
    # Before pouring, the right TCP (holding the bottle 0.12 m above its base) stands beside
    # the glass on its right (-y) and above its rim, so that turning the bottle 90 degrees
    # about x brings its mouth over the glass.
    pour:
      tcp_offset_min: [-0.03, -0.20, 0.17]
      tcp_offset_max: [0.03, -0.13, 0.24]
