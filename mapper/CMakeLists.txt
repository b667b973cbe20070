# evg::mapper: stereo, evidence, registration, colour, learning. Never depends on sim.
find_package(octomap REQUIRED)
find_package(NLopt REQUIRED)
file(GLOB EVG_MAPPER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
evg_module(mapper
  SOURCES ${EVG_MAPPER_SOURCES}
  PUBLIC evg::core evg::io
  PRIVATE TBB::tbb TBB::tbbmalloc nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES} NLopt::nlopt)
if(TARGET evg_mapper)
  target_include_directories(evg_mapper PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()
if(TARGET evg_mapper AND EVG_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  file(GLOB EVG_MAPPER_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  # The Middlebury comparison has its own main() (and is the only user of OpenCV's stereo).
  list(FILTER EVG_MAPPER_BENCH EXCLUDE REGEX "middlebury_compare\\.cpp$")
  find_package(OpenCV REQUIRED COMPONENTS core calib3d imgproc)
  add_executable(middlebury_compare ${CMAKE_CURRENT_SOURCE_DIR}/bench/middlebury_compare.cpp)
  target_link_libraries(middlebury_compare PRIVATE evg::warnings evg::mapper ${OpenCV_LIBS})
  if(EVG_MAPPER_BENCH)
    find_package(OpenCV REQUIRED COMPONENTS core calib3d imgproc)
    add_executable(bench_mapper ${EVG_MAPPER_BENCH})
    target_link_libraries(bench_mapper PRIVATE evg::warnings evg::mapper TBB::tbb
                          ${OCTOMAP_LIBRARIES} ${OpenCV_LIBS} benchmark::benchmark_main)
    target_include_directories(bench_mapper PRIVATE ${OCTOMAP_INCLUDE_DIRS})
    target_compile_definitions(bench_mapper PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
