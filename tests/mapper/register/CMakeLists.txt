evg_tests_per_file(mapper_register LIBS evg::register evg::mapper_testing
  FILES register_known_answer_test.cpp corridor_weak_test.cpp bad_input_test.cpp
        motion_prior_test.cpp)
