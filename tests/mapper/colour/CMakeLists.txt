evg_tests_per_file(mapper_colour LIBS evg::colour
  FILES colour_bricks_test.cpp colour_projection_test.cpp)
evg_sees_internals(mapper_colour_colour_projection_test colour)  # the reference kernel
