# evg::physics: bodies settled under gravity and the robot's body checked along a path, with
# Bullet (double precision) kept inside the .cpp files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
evg_module(physics
  SOURCES src/bodies.cpp src/bullet_shapes.cpp src/hull_part.cpp src/robot_path.cpp
          src/settle.cpp
  PUBLIC evg::core
  PRIVATE PkgConfig::BULLET)
if(EVG_BUILD_BENCHMARKS)
  add_executable(bench_physics bench/physics_bench.cpp)
  target_link_libraries(bench_physics PRIVATE evg::warnings evg::physics benchmark::benchmark_main)
  # The tests' meshes of known geometry (physics_scenes.hpp), not a copy of them.
  target_include_directories(bench_physics PRIVATE ${PROJECT_SOURCE_DIR}/tests/physics)
  set_target_properties(bench_physics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
