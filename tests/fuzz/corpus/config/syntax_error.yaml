body:
  mass: [1
