# Peers: OctoMap's own ray insertion (bench_peers, and octomap_peer_map for whole data sets) and OpenCV's SGBM on Middlebury
# (middlebury_compare). Built only when the peer library is found.
find_package(octomap QUIET)
if(octomap_FOUND)
  add_executable(bench_peers octomap_peer_bench.cpp octomap_insertion.cpp)
  target_link_libraries(bench_peers PRIVATE evg::warnings evg::map evg::mapper_testing TBB::tbb
                        ${OCTOMAP_LIBRARIES} benchmark::benchmark_main)
  target_include_directories(bench_peers PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(bench_peers PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(bench_peers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  add_executable(octomap_peer_map octomap_peer_map.cpp octomap_insertion.cpp)
  target_link_libraries(octomap_peer_map PRIVATE evg::warnings evg::map evg::io
                        ${OCTOMAP_LIBRARIES})
  target_include_directories(octomap_peer_map PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  set_target_properties(octomap_peer_map PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
else()
  message(STATUS "OctoMap not found: bench_peers (OctoMap insertion) not built")
endif()
find_package(OpenCV QUIET COMPONENTS core calib3d imgproc)
if(OpenCV_FOUND)
  add_executable(middlebury_compare middlebury_compare.cpp)
  target_link_libraries(middlebury_compare PRIVATE evg::warnings evg::stereo evg::io ${OpenCV_LIBS})
  target_compile_definitions(middlebury_compare PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(middlebury_compare PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
else()
  message(STATUS "OpenCV not found: middlebury_compare (SGBM peer) not built")
endif()
