# evg::mapper_testing: synthetic stereo scenes for tests and benchmarks; the product never
# links it.
evg_module(mapper_testing
  SOURCES src/stereo_synthetic.cpp
  PUBLIC evg::core
  PRIVATE TBB::tbb)
