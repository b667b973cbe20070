# Command-line tests: each *_test.cpp runs the built evgrid binary (path in EVG_EVGRID).
evg_tests_per_file(apps LIBS evg::io FILES calibrate_cli_test.cpp output_guard_cli_test.cpp
  simulate_cli_test.cpp export_training_cli_test.cpp batch_cli_test.cpp batch_slurm_cli_test.cpp
  register_cli_test.cpp command_line_errors_cli_test.cpp robot_cli_test.cpp generate_cli_test.cpp)
foreach(test ${EVG_TESTS_ADDED})
  target_compile_definitions(${test} PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
  add_dependencies(${test} evgrid)
endforeach()
target_link_libraries(apps_register_cli_test PRIVATE nlohmann_json::nlohmann_json)
# evgrid batch --slurm on a real one-node Slurm (slurm-wlm, munge) started by the test itself;
# skipped (exit 77) where Slurm cannot start, never passed.
add_test(NAME BatchSlurm.FourJobArrayOnASingleNodeSlurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch_slurm_single_node_test.sh
                 $<TARGET_FILE:evgrid> ${PROJECT_SOURCE_DIR})
set_tests_properties(BatchSlurm.FourJobArrayOnASingleNodeSlurm PROPERTIES SKIP_RETURN_CODE 77
                     TIMEOUT 400)
