evg_tests_per_file(mapper_views LIBS evg::views
  FILES views_render_test.cpp)
evg_sees_internals(mapper_views_views_render_test views)  # the reference kernel
