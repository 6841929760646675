goal:
  - {filled: glass}
  - {held: bottle}
