# One test executable per *_test.cpp, so one unit's breakage does not hide the others.
file(GLOB EVG_MAPPER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT TARGET evg_mapper)
  return()
endif()
foreach(src ${EVG_MAPPER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  evg_test(mapper_${name} SOURCES ${src} LIBS evg::mapper evg::test_support)
endforeach()
