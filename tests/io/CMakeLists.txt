hrom_add_test(test_io
  test_config_load.cpp
  test_config_errors.cpp
  test_output.cpp
  test_csv_writer.cpp
  test_plan_csv.cpp)
