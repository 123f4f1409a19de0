ground:
  stiffness: 6000
  damping: 200
