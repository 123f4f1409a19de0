find_package(CLI11 REQUIRED)
find_package(benchmark QUIET)

# Programs are added below, one block each.
