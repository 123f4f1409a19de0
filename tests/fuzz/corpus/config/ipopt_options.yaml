mpc:
  ipopt:
    mu_init: 1e-3
    print_level: 2
    linear_solver: mumps
ocp:
  ipopt: {tol: 1, bound_push: 0.5}
