hrom_add_test(test_e2e test_walk_cli.cpp test_optimal_cli.cpp)
add_dependencies(test_e2e hrom-walk)
target_compile_definitions(test_e2e PRIVATE HROM_WALK_EXE="$<TARGET_FILE:hrom-walk>"
                                            HROM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
