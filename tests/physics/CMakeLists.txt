evg_tests_per_file(physics LIBS evg::physics
  FILES hull_part_test.cpp robot_path_test.cpp settle_test.cpp settle_errors_test.cpp)
