evg_tests_per_file(sim LIBS evg::sim
  FILES calibration_error_test.cpp camera_response_stages_test.cpp material_patterns_test.cpp
        pose_noise_model_test.cpp projector_pattern_test.cpp render_analytic_test.cpp
        render_consistency_test.cpp scene_errors_test.cpp scene_hallway_test.cpp
        scene_mesh_loader_test.cpp scene_parser_test.cpp scene_solids_test.cpp
        simulate_contact_sheet_test.cpp simulate_quick_run_test.cpp traverse_plan_test.cpp traverse_path_test.cpp
        triangle_box_overlap_test.cpp truth_observed_test.cpp truth_voxelize_test.cpp
        robot_check_test.cpp simulate_training_camera_test.cpp)
# Tests that hold a fast kernel to its reference see the library's private headers.
evg_sees_internals(sim_truth_observed_test sim)
evg_sees_internals(sim_truth_voxelize_test sim)
