evg_tests_per_file(mapper_map LIBS evg::map evg::mapper_testing
  FILES map_builder_views_test.cpp registered_map_test.cpp stereo_hits_test.cpp
        plane_registration_test.cpp)
