# Filling the glass (§VII-C.2, §VIII Exp. 3) from a goal: the glass filled, the bottle still in
# a hand. The scene is data/scenes/fill_glass.yaml with the glass moved far to the left (y 0.45)
# and the bottle far to the right (y -0.50): the right arm, which alone reaches the bottle,
# cannot pour into the glass where it stands, so the plan has to bring them together first:
# the left arm moves the glass, as data/sequences/fill_glass.txt does, or the right arm puts the
# bottle down where the left arm takes it. Five actions suffice: the six-action sequence's
# move_away is not needed here (docs/planning.md says why). `ctamp plan --scene fill_glass`.
# Format: docs/formats/scene.md, goals: docs/planning.md.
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
    pose: {x: 0.62, y: 0.45, yaw_deg: 0}
  bottle:
    kind: bottle
    radius: 0.04
    height: 0.28
    grasps:
      side: {delta: 0.12, epsilon: 0.05}
    location: table
    orientation: Oz1
    pose: {x: 0.62, y: -0.50, yaw_deg: 0}
    # Before pouring, the right TCP (holding the bottle 0.12 m above its base) stands beside
    # the glass on its right (-y) and above its rim, so that turning the bottle 90 degrees
    # about x brings its mouth over the glass.
    pour:
      tcp_offset_min: [-0.03, -0.20, 0.17]
      tcp_offset_max: [0.03, -0.13, 0.24]
goal:
  - {filled: glass}
  - {held: bottle}
