hrom_add_test(test_collocation
  test_known_answers.cpp
  test_derivatives.cpp
  test_interface.cpp
  test_gauss_newton.cpp
  test_parallel.cpp
  test_heap.cpp)
