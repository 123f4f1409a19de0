# Bad input, numerical faults, determinism and threads. The bad-input and
# fault tests run the real hrom-walk; temp files go to this folder, named by PID.
hrom_add_test(test_robustness test_bad_input.cpp test_faults.cpp test_threads.cpp)
add_dependencies(test_robustness hrom-walk)
find_package(Threads REQUIRED)
target_link_libraries(test_robustness PRIVATE Threads::Threads)
target_compile_definitions(test_robustness PRIVATE HROM_WALK_EXE="$<TARGET_FILE:hrom-walk>"
                                                   HROM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
