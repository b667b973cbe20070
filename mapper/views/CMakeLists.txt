# evg::views: panoramas, runthroughs and the plan view of a coloured grid (docs/views.md).
evg_module(views
  SOURCES src/views.cpp src/panorama.cpp src/plan_view.cpp
  PUBLIC evg::core evg::io evg::colour
  PRIVATE TBB::tbb)
