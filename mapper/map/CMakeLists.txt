# evg::map: the pipeline from a data set's views to an evidence grid (docs/sensor-model.md).
evg_module(map
  SOURCES src/map_builder.cpp src/registered_map.cpp src/stereo_hits.cpp
  PUBLIC evg::core evg::io evg::stereo evg::evidence evg::register
  PRIVATE TBB::tbb)
