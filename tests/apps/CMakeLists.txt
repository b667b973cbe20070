# Command-line tests: each *_test.cpp runs the built evgrid binary (path in EVG_EVGRID).
evg_tests_per_file(apps LIBS evg::io FILES calibrate_cli_test.cpp output_guard_cli_test.cpp
  simulate_cli_test.cpp export_training_cli_test.cpp batch_cli_test.cpp register_cli_test.cpp
  command_line_errors_cli_test.cpp failed_runs_write_nothing_cli_test.cpp)
foreach(test ${EVG_TESTS_ADDED})
  target_compile_definitions(${test} PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
  add_dependencies(${test} evgrid)
endforeach()
target_link_libraries(apps_register_cli_test PRIVATE nlohmann_json::nlohmann_json)

# Transactional outputs (issue 16): kill -9 at random moments and concurrent pairs of simulate,
# map, learn and export on the quick configuration; every output whole, old or new, never half.
add_test(NAME TransactionalOutputs.KillAndConcurrentRunsLeaveOutputsWhole
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/transactional_outputs_trials.py
                 --evgrid $<TARGET_FILE:evgrid> --scene ${PROJECT_SOURCE_DIR}/scenes/hallway.scene
                 --trials 20)
set_tests_properties(TransactionalOutputs.KillAndConcurrentRunsLeaveOutputsWhole PROPERTIES
                     TIMEOUT 900)
