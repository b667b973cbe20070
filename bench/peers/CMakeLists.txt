# Peers: OctoMap's own ray insertion (bench_peers, and octomap_peer_map for whole data sets),
# OpenCV's SGBM on Middlebury (middlebury_compare) and PCL's ICP, GICP and NDT on
# stress-registration's pairs (pcl_registration_peer). Built only when the peer library is found.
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
# PCL is large: scripts/reproduce installs it (libpcl-dev), scripts/test does not. Found by its
# headers and libraries, not PCLConfig.cmake: Debian's config loads all of VTK, whose MPI target
# fails to configure without an MPI package, though registration needs none of it.
find_path(PCL_REGISTRATION_INCLUDE pcl/registration/gicp.h PATH_SUFFIXES pcl-1.14 pcl-1.13 pcl-1.12)
find_library(PCL_REGISTRATION_LIBRARY pcl_registration)
find_library(PCL_SEARCH_LIBRARY pcl_search)
find_library(PCL_FILTERS_LIBRARY pcl_filters)  # NDT's voxel covariances
find_library(PCL_KDTREE_LIBRARY pcl_kdtree)
find_library(PCL_COMMON_LIBRARY pcl_common)
find_path(FLANN_INCLUDE flann/flann.hpp)
find_library(LZ4_LIBRARY lz4)
if(PCL_REGISTRATION_INCLUDE AND PCL_REGISTRATION_LIBRARY AND PCL_SEARCH_LIBRARY AND
   PCL_KDTREE_LIBRARY AND PCL_COMMON_LIBRARY AND PCL_FILTERS_LIBRARY AND FLANN_INCLUDE AND LZ4_LIBRARY)
  add_executable(pcl_registration_peer pcl_registration_peer.cpp)
  target_link_libraries(pcl_registration_peer PRIVATE evg::warnings evg::register evg::io
                        nlohmann_json::nlohmann_json ${PCL_REGISTRATION_LIBRARY}
                        ${PCL_FILTERS_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY}
                        ${PCL_COMMON_LIBRARY}
                        ${LZ4_LIBRARY})
  target_include_directories(pcl_registration_peer SYSTEM PRIVATE ${PCL_REGISTRATION_INCLUDE}
                             ${FLANN_INCLUDE})
  set_target_properties(pcl_registration_peer PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
else()
  message(STATUS "PCL not found: pcl_registration_peer (ICP, GICP, NDT peers) not built")
endif()
