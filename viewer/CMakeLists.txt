# evg::viewer: a run's grid, truth verdicts, stops and images prepared for the browser page of
# `evgrid view` (docs/viewer.md). Depends on core, io and metrics (the verdicts and bands).
evg_module(viewer
  SOURCES src/run_files.cpp src/cells.cpp src/export.cpp
  PUBLIC evg::core evg::io
  PRIVATE evg::metrics nlohmann_json::nlohmann_json)
add_subdirectory(web)
