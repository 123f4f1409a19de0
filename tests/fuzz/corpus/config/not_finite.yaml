sim:
  dt: .nan
  duration: 1e999
