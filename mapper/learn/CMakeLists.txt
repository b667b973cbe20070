# evg::learn: sensor-model learning by colour variance (docs/learning.md).
evg_module(learn
  SOURCES src/learn.cpp src/learn_checkpoint.cpp src/learn_optimise.cpp src/learn_plot.cpp
  PUBLIC evg::core evg::io evg::evidence evg::map evg::colour evg::views
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json NLopt::nlopt)
