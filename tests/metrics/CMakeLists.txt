if(TARGET evg_metrics)
  evg_tests_per_file(metrics evg::metrics)
endif()
