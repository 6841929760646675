goal:
  - {object: cup1, in: tray}
