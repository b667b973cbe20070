evg_tests_per_file(metrics LIBS evg::metrics
  FILES baseline_test.cpp distance_transform_test.cpp grid_score_test.cpp
        likelihood_calibration_test.cpp range_score_truth_test.cpp score_cli_test.cpp score_inputs_test.cpp
        score_pictures_test.cpp traversable_test.cpp)
evg_sees_internals(metrics_distance_transform_test metrics)  # the reference kernel
