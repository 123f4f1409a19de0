body: &a
  x: *a
