if(TARGET evg_mapper)
  evg_tests_per_file(mapper evg::mapper)
endif()
