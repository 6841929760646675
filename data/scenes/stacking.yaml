# Stacking cups (§VIII, Experiment 2, Fig. 14): move one cup on the table, then stack the two
# others on it with the same orientation (the cups have handles). The cups are grasped from the
# side (as Justin does in Fig. 1), high enough (delta 0.08) for the hand to clear the rim of the
# cup below, and nest only 2 cm (stack_height 0.07). The pile is built in `stack_area`, a
# 20 x 40 cm area at the far left of the table, where the left arm stacks near full extension
# as Justin does in Fig. 1. Kinematically constrained: a side grasp fixes the approach
# direction, which the left arm can take there only in a narrow range, so the first cup's pose
# decides whether the stacks are reachable.
# Format: docs/formats/scene.md. Units: metres, radians.
name: stacking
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
