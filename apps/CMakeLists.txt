find_package(CLI11 REQUIRED)
find_package(benchmark QUIET)

# Programs are added below, one block each.

# hrom-bench-collocation: Kelly's cart-pole swing-up; exact vs limited-memory vs FD derivatives.
add_executable(hrom-bench-collocation bench_collocation.cpp)
target_link_libraries(hrom-bench-collocation PRIVATE hrom::hrom CLI11::CLI11 hrom_warnings)
