goal:
  - {object: cup2, on: cup1}
  - {away: left_hand}
  - {held: cup3}
