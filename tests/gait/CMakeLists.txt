hrom_add_test(test_gait test_bezier.cpp test_trot_gait.cpp)
