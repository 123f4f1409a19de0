hrom_add_test(test_math test_dual2.cpp test_pack.cpp)
