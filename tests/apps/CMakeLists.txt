# Command-line tests: each *_test.cpp runs the built evgrid binary (path in EVG_EVGRID).
evg_tests_per_file(apps LIBS evg::io FILES calibrate_cli_test.cpp output_guard_cli_test.cpp
  simulate_cli_test.cpp export_training_cli_test.cpp batch_cli_test.cpp batch_slurm_cli_test.cpp
  register_cli_test.cpp command_line_errors_cli_test.cpp robot_cli_test.cpp generate_cli_test.cpp
  failed_runs_write_nothing_cli_test.cpp)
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

# Transactional outputs (issue 16): kill -9 at random moments and concurrent pairs of simulate,
# map, learn and export on the quick configuration; every output whole, old or new, never half.
add_test(NAME TransactionalOutputs.KillAndConcurrentRunsLeaveOutputsWhole
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/transactional_outputs_trials.py
                 --evgrid $<TARGET_FILE:evgrid> --scene ${PROJECT_SOURCE_DIR}/scenes/hallway.scene
                 --trials 20)
set_tests_properties(TransactionalOutputs.KillAndConcurrentRunsLeaveOutputsWhole PROPERTIES
                     TIMEOUT 900)
