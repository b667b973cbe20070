# evg::register: a partial evidence grid registered to a working grid (docs/registration.md).
evg_module(register
  SOURCES src/target.cpp src/samples.cpp src/register.cpp src/pose_text.cpp src/plane_target.cpp
  PUBLIC evg::core
  PRIVATE TBB::tbb)
