# evg::colour: projecting the plain images onto the grid's occupied cells (docs/views.md).
evg_module(colour
  SOURCES src/colour.cpp src/colour_bricks.cpp src/colour_fast.cpp src/colour_reference.cpp
          src/colour_sources.cpp
  PUBLIC evg::core evg::io
  PRIVATE TBB::tbb)
