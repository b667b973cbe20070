# Command-line tests: each *_test.cpp runs the built evgrid binary (path in EVG_EVGRID).
evg_tests_per_file(apps LIBS evg::io FILES calibrate_cli_test.cpp output_guard_cli_test.cpp
  simulate_cli_test.cpp export_training_cli_test.cpp batch_cli_test.cpp batch_slurm_cli_test.cpp
  register_cli_test.cpp command_line_errors_cli_test.cpp robot_cli_test.cpp generate_cli_test.cpp
  failed_runs_write_nothing_cli_test.cpp rubber_sheet_cli_test.cpp likelihood_cli_test.cpp)
foreach(test ${EVG_TESTS_ADDED})
  target_compile_definitions(${test} PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
  add_dependencies(${test} evgrid)
endforeach()
target_link_libraries(apps_register_cli_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(apps_rubber_sheet_cli_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(apps_likelihood_cli_test PRIVATE nlohmann_json::nlohmann_json)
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

# docs/reliability.md's table of bad inputs and faults: one test per row of bad_inputs.cases
# (BadInputs.<Id>), each after one shared fixture (a quick data set and files made from it).
set(bad_inputs_dir ${CMAKE_CURRENT_BINARY_DIR}/bad-inputs)
set(bad_inputs_env EVG_BIN=$<TARGET_FILE:evgrid>)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.cases)
# Only the ids are taken from the file: its shell commands hold ';' and unbalanced '[', which
# a CMake list would split or join.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.cases bad_input_text)
string(REGEX MATCHALL "\n[A-Za-z]+[|][0-9]" bad_input_rows "\n${bad_input_text}")
add_test(NAME BadInputs.Fixture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.sh fixture ${bad_inputs_dir})
set_tests_properties(BadInputs.Fixture PROPERTIES FIXTURES_SETUP bad_inputs
                     ENVIRONMENT "${bad_inputs_env}" TIMEOUT 900)
foreach(row ${bad_input_rows})
  string(REGEX MATCH "[A-Za-z]+" id "${row}")
  add_test(NAME BadInputs.${id}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.sh check ${bad_inputs_dir} ${id})
  set_tests_properties(BadInputs.${id} PROPERTIES FIXTURES_REQUIRED bad_inputs
                       ENVIRONMENT "${bad_inputs_env}" TIMEOUT 300)
endforeach()
