add_library(evg_test_support STATIC temp_dir.cpp cli_run.cpp)
add_library(evg::test_support ALIAS evg_test_support)
target_include_directories(evg_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evg_test_support PUBLIC evg::core GTest::gtest PRIVATE evg::warnings)
