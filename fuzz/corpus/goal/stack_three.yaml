goal:
  - {object: cup1, on: stack_area, orientation: Oz1}
  - {object: cup2, on: cup1}
  - {object: cup3, on: cup2}
