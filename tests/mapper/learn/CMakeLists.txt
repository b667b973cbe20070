evg_tests_per_file(mapper_learn LIBS evg::learn
  FILES learn_criterion_test.cpp)
