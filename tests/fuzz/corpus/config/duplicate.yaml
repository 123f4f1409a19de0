body:
  mass: 4
  mass: 5
