evg_tests_per_file(mapper_stereo LIBS evg::stereo evg::mapper_testing
  FILES interest_sectors_test.cpp matcher_accuracy_test.cpp matcher_reference_test.cpp
        rectify_remap_test.cpp rubber_sheet_test.cpp)
# Tests that hold a fast kernel to its reference see the library's private headers.
evg_sees_internals(mapper_stereo_matcher_reference_test stereo)
