# evg::sim: scenes, Embree rendering, exact truth. Heavy libraries stay private.
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
evg_module(sim
  SOURCES src/calibration.cpp src/camera_response.cpp src/contact_sheet.cpp
          src/material_patterns.cpp src/mesh_loader.cpp src/noise.cpp
          src/pose_noise.cpp src/projector.cpp src/render.cpp src/render_embree.cpp
          src/render_shade.cpp src/render_trace.cpp src/scene_objects.cpp src/scene_params.cpp
          src/scene_parse_world.cpp src/scene_parser.cpp src/scene_reader.cpp src/simulate.cpp
          src/simulate_plan.cpp src/simulate_views.cpp src/solids.cpp src/solids_plant.cpp
          src/traverse.cpp src/triangle_box.cpp src/truth_observed.cpp src/truth_reference.cpp
          src/truth_voxelize.cpp src/voxel_interior.cpp src/voxel_prepare.cpp src/world.cpp
          src/robot_check.cpp src/scene_parse_robot.cpp
  PUBLIC evg::core evg::io evg::physics
  PRIVATE embree assimp::assimp yaml-cpp TBB::tbb OpenImageIO::OpenImageIO
          nlohmann_json::nlohmann_json)
if(EVG_BUILD_BENCHMARKS)
  add_executable(bench_sim bench/render_bench.cpp bench/scene_bench.cpp bench/truth_bench.cpp)
  target_link_libraries(bench_sim PRIVATE evg::warnings evg::sim embree TBB::tbb
                        benchmark::benchmark_main)
  evg_sees_internals(bench_sim sim)
  target_compile_definitions(bench_sim PRIVATE EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(bench_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
