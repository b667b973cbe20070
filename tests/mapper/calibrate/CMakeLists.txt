evg_tests_per_file(mapper_calibrate LIBS evg::calibrate evg::mapper_testing
  FILES self_calibration_test.cpp rig_check_test.cpp colour_calibration_test.cpp)
