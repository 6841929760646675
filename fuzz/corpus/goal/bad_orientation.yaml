goal:
  - {object: cup1, on: tray, orientation: Oz9}
