# bench_mapper: Google Benchmark targets of the mapper's stages (docs/performance.md).
add_executable(bench_mapper stereo_bench.cpp evidence_bench.cpp colour_bench.cpp
                            whole_view_bench.cpp register_bench.cpp)
target_link_libraries(bench_mapper PRIVATE evg::warnings evg::stereo evg::evidence evg::map
                      evg::colour evg::views evg::register evg::mapper_testing TBB::tbb
                      benchmark::benchmark_main)
# Kernels are benchmarked against their reference versions, private to each stage.
evg_sees_internals(bench_mapper stereo evidence colour)
target_compile_definitions(bench_mapper PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_mapper PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
