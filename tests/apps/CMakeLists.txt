# Command-line tests: each *_test.cpp runs the built evgrid binary (path in EVG_EVGRID).
evg_tests_per_file(apps LIBS evg::io FILES calibrate_cli_test.cpp output_guard_cli_test.cpp
  simulate_cli_test.cpp export_training_cli_test.cpp batch_cli_test.cpp register_cli_test.cpp
  command_line_errors_cli_test.cpp
  robot_cli_test.cpp generate_cli_test.cpp)
foreach(test ${EVG_TESTS_ADDED})
  target_compile_definitions(${test} PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
  add_dependencies(${test} evgrid)
endforeach()
target_link_libraries(apps_register_cli_test PRIVATE nlohmann_json::nlohmann_json)
