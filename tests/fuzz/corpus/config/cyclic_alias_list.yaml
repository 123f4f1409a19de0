init:
  euler: &a [1, *a, 2]
