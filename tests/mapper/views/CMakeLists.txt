evg_tests_per_file(mapper_views LIBS evg::views
  FILES views_render_test.cpp)
