goal:
  - {object: cup1, on: cup1}
