# One test executable per *_test.cpp, so one unit's breakage does not hide the others.
file(GLOB EVG_METRICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT TARGET evg_metrics)
  return()
endif()
foreach(src ${EVG_METRICS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  evg_test(metrics_${name} SOURCES ${src} LIBS evg::metrics evg::test_support)
endforeach()
