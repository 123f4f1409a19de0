# The closed-loop walk: its initial stance on the terrain and its fall detection.
hrom_add_test(test_sim test_initial_stance.cpp test_walk_falls.cpp)
