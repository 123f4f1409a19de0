# The NLP solvers: Ipopt's adapter and front end, its option registry, the process's
# allocator set-up for repeated solves. Part of hrom_collocation (which links Ipopt).
target_sources(hrom_collocation PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/adapter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/heap.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/registry.cpp)
# hrom's own interior-point solver (Eigen's sparse LDL^T, no MUMPS).
target_sources(hrom_collocation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/interior_point/solver.cpp)
