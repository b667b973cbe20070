# evg::metrics: scores of grids and ranges against the truth.
file(GLOB EVG_METRICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
evg_module(metrics
  SOURCES ${EVG_METRICS_SOURCES}
  PUBLIC evg::core evg::io evg::mapper
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
if(TARGET evg_metrics AND EVG_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  file(GLOB EVG_METRICS_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(EVG_METRICS_BENCH)
    add_executable(bench_metrics ${EVG_METRICS_BENCH})
    target_link_libraries(bench_metrics PRIVATE evg::warnings evg::metrics TBB::tbb benchmark::benchmark_main)
  endif()
endif()
