goal:
  - {object: cup2, on: cup1}
