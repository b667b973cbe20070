evg_tests_per_file(mapper_export LIBS evg::export
  FILES export_files_test.cpp)
