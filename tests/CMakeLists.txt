include(GoogleTest)

# evg_test(NAME SOURCES... LIBS ...): one gtest executable, discovered by ctest.
function(evg_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE evg::warnings GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    EVG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EVG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# evg_tests_per_file(PREFIX FILES a_test.cpp ... LIBS ...): one test executable per listed
# *_test.cpp, so one unit's breakage does not hide the others. EVG_TESTS_ADDED lists them.
function(evg_tests_per_file prefix)
  cmake_parse_arguments(T "" "" "FILES;LIBS" ${ARGN})
  set(added)
  foreach(src ${T_FILES})
    get_filename_component(name ${src} NAME_WE)
    evg_test(${prefix}_${name} SOURCES ${src} LIBS ${T_LIBS} evg::test_support)
    list(APPEND added ${prefix}_${name})
  endforeach()
  set(EVG_TESTS_ADDED ${added} PARENT_SCOPE)
endfunction()

# Script tests (the architecture check, tests/apps' trials) run with this interpreter.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Analytic scenes and helpers shared by the test suites.
add_subdirectory(support)
foreach(dir core physics sim mapper metrics training worldgen batch viewer apps)
  add_subdirectory(${dir})
endforeach()

# The dependency rule of docs/architecture.md, checked against what CMake links and what each
# library's sources include; the self-test plants violations and expects each one found.
add_test(NAME Architecture.DependenciesFollowTheTable
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-architecture
                 --deps ${PROJECT_BINARY_DIR}/evg_dependencies.tsv --root ${PROJECT_SOURCE_DIR})
add_test(NAME Architecture.CheckerFindsPlantedViolations
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-architecture --self-test)

# scripts/pose-error's split of each step's error along and across the path, on known steps.
add_test(NAME PoseError.StepErrorsSplitAlongAndAcrossThePath
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/pose-error --self-test)

# The world suite's quick configuration of one world: generate, simulate, calibrate, stereo,
# map, score, and the table (scripts/suite).
add_test(NAME Suite.QuickConfigurationOfOneWorld
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/suite --quick --only dev01
                 --out ${PROJECT_BINARY_DIR}/suite-quick)
set_tests_properties(Suite.QuickConfigurationOfOneWorld PROPERTIES
                     ENVIRONMENT "EVG_BIN=$<TARGET_FILE:evgrid>" TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "\\| dev01 \\| corridor 1001 \\|")

# Every figure of the docs has a reproduction (scripts/reproduce); the quick configuration of
# all of them runs here, so that none rots. It checks that each runs, not what it measures.
add_test(NAME Reproduce.QuickConfigurationOfEveryTable
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/reproduce --quick --fresh
                 --out ${PROJECT_BINARY_DIR}/reproduce-quick)
set_tests_properties(Reproduce.QuickConfigurationOfEveryTable PROPERTIES
                     ENVIRONMENT "EVG_BIN=$<TARGET_FILE:evgrid>;EVG_BENCH_DIR=${PROJECT_BINARY_DIR}/bin"
                     TIMEOUT 900)
