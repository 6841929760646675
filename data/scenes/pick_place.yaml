# Pick-and-place (§VIII, Experiment 1, Fig. 12): move the three cups from the table to the
# dish rack with the left arm. The rack stands at the far left of the table, at the limit of
# the left arm's reach: with a top grasp its near half is reachable in every orientation, its
# far-left corner not at all (the first cups must leave room where the arm still reaches). Format: docs/formats/scene.md. Units: metres, radians.
name: pick_place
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
  # The whole table top: a place keeps the cup's footprint on it, and the experiment
  # generator draws the cups' initial positions up to 2 cm from its near edge.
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
    stackable: true
    stack_height: 0.025
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.58, y: 0.12, yaw_deg: 0}
  cup2:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    stackable: true
    stack_height: 0.025
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.66, y: 0.02, yaw_deg: 30}
  cup3:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
    stackable: true
    stack_height: 0.025
    stack_same_orientation: true
    location: table
    orientation: Oz1
    pose: {x: 0.56, y: -0.08, yaw_deg: -45}
