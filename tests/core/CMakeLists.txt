evg_test(core_tests
  SOURCES camera_test.cpp grid_test.cpp grid_walk_test.cpp pose_test.cpp colour_gamma_test.cpp
  LIBS evg::core evg::test_support)
evg_test(io_tests
  SOURCES grid_io_test.cpp dataset_io_test.cpp image_io_test.cpp calibration_io_test.cpp
          ranges_io_roundtrip_test.cpp staged_output_test.cpp read_limits_test.cpp
          fuzz_regressions_test.cpp read_from_memory_test.cpp png_writer_test.cpp
  LIBS evg::io evg::test_support ZLIB::ZLIB)
