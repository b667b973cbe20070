evg_tests_per_file(mapper_colour LIBS evg::colour
  FILES colour_bricks_test.cpp colour_projection_test.cpp)
