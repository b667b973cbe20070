# evg::metrics: scores of grids and ranges against the truth. Depends on core and io only.
find_package(NLopt REQUIRED)  # the likelihood fit's local search
evg_module(metrics
  SOURCES src/baseline.cpp src/cell_counts.cpp src/distance_histogram.cpp
          src/distance_transform.cpp src/grid_score.cpp src/likelihood_calibration.cpp src/likelihood_fit.cpp src/range_score.cpp
          src/range_score_json.cpp src/score_inputs.cpp src/score_json.cpp src/score_pictures.cpp
          src/score_report.cpp src/traversable.cpp
  PUBLIC evg::core evg::io
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json NLopt::nlopt)
if(EVG_BUILD_BENCHMARKS)
  add_executable(bench_metrics bench/score_bench.cpp)
  target_link_libraries(bench_metrics PRIVATE evg::warnings evg::metrics TBB::tbb
                        benchmark::benchmark_main)
  evg_sees_internals(bench_metrics metrics)
  set_target_properties(bench_metrics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
