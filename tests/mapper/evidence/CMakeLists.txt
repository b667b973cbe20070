evg_tests_per_file(mapper_evidence LIBS evg::evidence
  FILES consistency_test.cpp evidence_batch_test.cpp evidence_cone_test.cpp
        prior_probe_grid_test.cpp probability_curve_test.cpp sensor_model_json_test.cpp)
evg_sees_internals(mapper_evidence_evidence_cone_test evidence)  # the reference kernel
