# evg::sim: scenes, Embree rendering, exact truth. Heavy libraries stay private.
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
file(GLOB EVG_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
evg_module(sim
  SOURCES ${EVG_SIM_SOURCES}
  PUBLIC evg::core evg::io
  PRIVATE embree assimp::assimp yaml-cpp TBB::tbb OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
if(TARGET evg_sim AND EVG_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  file(GLOB EVG_SIM_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(EVG_SIM_BENCH)
    add_executable(bench_sim ${EVG_SIM_BENCH})
    target_link_libraries(bench_sim PRIVATE evg::warnings evg::sim embree TBB::tbb benchmark::benchmark_main)
    target_compile_definitions(bench_sim PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
