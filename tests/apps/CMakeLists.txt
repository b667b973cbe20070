# Command-line tests: each *_test.cpp runs the built evgrid binary (path in EVG_EVGRID).
if(TARGET evgrid)
  evg_tests_per_file(apps evg::io)
  foreach(test ${EVG_TESTS_ADDED})
    target_compile_definitions(${test} PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
    add_dependencies(${test} evgrid)
  endforeach()
endif()
