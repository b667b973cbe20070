# evg::export: coloured PLY and OctoMap .bt exports of a grid (docs/grid-format.md).
evg_module(export
  SOURCES src/export.cpp
  PUBLIC evg::core evg::io
  PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(evg_export PRIVATE ${OCTOMAP_INCLUDE_DIRS})
