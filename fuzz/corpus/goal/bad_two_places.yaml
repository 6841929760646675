goal:
  - {object: cup1, on: tray}
  - {object: cup1, on: table}
