if(TARGET evg_sim)
  evg_tests_per_file(sim evg::sim)
endif()
