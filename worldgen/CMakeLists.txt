# evg::worldgen: generated worlds (docs/worlds.md) -- a seed becomes a scene file whose clutter
# evg::physics settled and whose traverse the robot's body can drive.
evg_module(worldgen
  SOURCES src/layout.cpp src/raster.cpp src/structure.cpp src/clutter.cpp
          src/scene_writer.cpp src/generate.cpp
  PUBLIC evg::core
  PRIVATE evg::sim evg::physics)
if(EVG_BUILD_BENCHMARKS)
  add_executable(bench_worldgen bench/worldgen_bench.cpp)
  target_link_libraries(bench_worldgen PRIVATE evg::warnings evg::worldgen evg::sim
                        benchmark::benchmark_main)
  target_compile_definitions(bench_worldgen PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(bench_worldgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
