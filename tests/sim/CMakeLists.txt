# The closed-loop walk: its initial stance on the terrain, its fall detection and its fans.
hrom_add_test(test_sim test_initial_stance.cpp test_walk_falls.cpp test_fans.cpp test_stepped_walk.cpp)
