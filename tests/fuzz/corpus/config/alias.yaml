body: &a
  mass: 4
legs: *a
