cmake_minimum_required(VERSION 3.20)
project(evgrid VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(EVG_BUILD_TESTS "Build the test suite" ON)
option(EVG_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)

include(cmake/warnings.cmake)
if(EVG_BUILD_BENCHMARKS)
  # Modules add their own bench/ targets (bench_<module>) when this is on.
  find_package(benchmark REQUIRED)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(mapper)
add_subdirectory(metrics)
add_subdirectory(training)
add_subdirectory(viewer)
add_subdirectory(apps)
if(EVG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

evg_write_dependencies(${PROJECT_BINARY_DIR}/evg_dependencies.tsv evgrid)

if(EVG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
