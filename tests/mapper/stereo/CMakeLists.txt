evg_tests_per_file(mapper_stereo LIBS evg::stereo evg::mapper_testing
  FILES interest_sectors_test.cpp matcher_accuracy_test.cpp matcher_reference_test.cpp
        rectify_remap_test.cpp)
# The reference-matcher test sees the kernel headers private to evg::stereo.
target_include_directories(mapper_stereo_matcher_reference_test
  PRIVATE ${PROJECT_SOURCE_DIR}/mapper/stereo/src)
