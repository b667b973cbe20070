# evg::map: the pipeline from a data set's views to an evidence grid (docs/sensor-model.md).
evg_module(map
  SOURCES src/map_builder.cpp
  PUBLIC evg::core evg::io evg::stereo evg::evidence
  PRIVATE TBB::tbb)
