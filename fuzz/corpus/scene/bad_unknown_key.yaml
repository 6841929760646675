# A minimal scene with one defect (see src/ctamp/scene/scene_test.cc).
name: bad
bodies:
  table:
    size: [0.6, 1.2, 0.05]
    position: [0.6, 0.0, 0.775]
locations:
  table:
    body: table
    size: [0.5, 1.1]
    position: [0.6, 0.0]
objects:
  cup1:
    kind: cup
    colour: red
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.07, epsilon: 0.01}
    location: table
    pose: {x: 0.6, y: 0.2, yaw_deg: 0}
