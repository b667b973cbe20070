# evg::stereo: rectification, the interest operator and the trinocular matcher (docs/stereo.md).
evg_module(stereo
  SOURCES src/rectify.cpp src/interest.cpp src/matcher.cpp src/matcher_geometry.cpp
          src/matcher_kernel.cpp src/matcher_kernel_avx512.cpp src/matcher_reference.cpp
          src/rubber_sheet.cpp src/stereo.cpp
  PUBLIC evg::core evg::io
  PRIVATE TBB::tbb TBB::tbbmalloc)
