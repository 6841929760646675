# An infeasible goal: cup1 stands on a counter beyond the table, where no arm reaches it in any
# orientation or grasp, and is to go onto the tray. Every plan starts with a pick of cup1, and
# every such prefix is inconsistent: the loop proves `infeasible` up to the bound by prefix
# filtering alone, without any geometric search. `ctamp plan --scene unreachable`.
# Format: docs/formats/scene.md, goals: docs/planning.md.
name: unreachable
bodies:
  table:
    size: [0.70, 1.60, 0.05]
    position: [0.80, 0.00, 0.775]
  tray:
    size: [0.30, 0.40, 0.02]
    position: [0.70, -0.45, 0.81]
  counter:
    size: [0.30, 0.60, 0.05]
    position: [1.45, 0.00, 0.775]
locations:
  table:
    body: table
    position: [0.80, 0.00]
    size: [0.62, 1.52]
  tray:
    body: tray
    position: [0.70, -0.45]
    size: [0.24, 0.34]
  counter:
    body: counter
    position: [1.45, 0.00]
    size: [0.26, 0.56]
objects:
  cup1:
    kind: cup
    radius: 0.04
    height: 0.09
    grasps:
      top: {delta: 0.08, epsilon: 0.01}
      side: {delta: 0.05, epsilon: 0.05}
      bottom: {delta: 0.03, epsilon: 0.01}
    location: counter
    orientation: Oz1
    pose: {x: 1.45, y: 0.10, yaw_deg: 0}
goal:
  - {object: cup1, on: tray}
