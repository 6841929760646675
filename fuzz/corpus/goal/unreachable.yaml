goal:
  - {object: cup1, on: tray}
