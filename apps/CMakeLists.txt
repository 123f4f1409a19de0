find_package(CLI11 REQUIRED)

# Programs are added below, one block each.

# hrom-walk: the CLI.
add_executable(hrom-walk hrom_walk.cpp)
target_link_libraries(hrom-walk PRIVATE hrom::hrom CLI11::CLI11 hrom_warnings)
install(TARGETS hrom-walk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(NOT HROM_BUILD_BENCHMARKS)
  return()
endif()

# hrom-bench-core: cost of the dynamics, RK4, AD vs FD Jacobians, the walk's real-time factor.
add_executable(hrom-bench-core bench_core.cpp)
target_link_libraries(hrom-bench-core PRIVATE hrom::hrom hrom_warnings)
# Its fast-path row times the simulator's private FastDynamics (src/sim/).
target_include_directories(hrom-bench-core PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Its header names the CPU the build targets (HROM_ARCH, resolved), which its figures depend on.
target_compile_definitions(hrom-bench-core PRIVATE HROM_ARCH_NAME="${HROM_MARCH}")

# hrom-bench-collocation: Kelly's cart-pole swing-up; exact vs limited-memory vs FD derivatives.
add_executable(hrom-bench-collocation bench_collocation.cpp)
target_link_libraries(hrom-bench-collocation PRIVATE hrom::hrom CLI11::CLI11 hrom_warnings)

# hrom-bench-mpc: the receding-horizon controller's solve times; exact vs FD derivatives.
add_executable(hrom-bench-mpc bench_mpc.cpp)
target_link_libraries(hrom-bench-mpc PRIVATE hrom::hrom CLI11::CLI11 hrom_warnings)
target_include_directories(hrom-bench-mpc PRIVATE ${PROJECT_SOURCE_DIR}/src)
