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

# Analytic scenes and helpers shared by the test suites.
add_subdirectory(support)
foreach(dir core sim mapper metrics apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
