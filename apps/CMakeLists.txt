# The one `evgrid` command line. Each subcommand is a cmd_*.cpp that registers itself.
file(GLOB EVG_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evgrid/cmd_*.cpp)
add_executable(evgrid evgrid/main.cpp evgrid/command.cpp evgrid/terminal.cpp ${EVG_COMMAND_SOURCES})
target_link_libraries(evgrid PRIVATE evg::warnings evg::core evg::io CLI11::CLI11)
foreach(lib sim mapper metrics)
  if(TARGET evg::${lib})
    target_link_libraries(evgrid PRIVATE evg::${lib})
  endif()
endforeach()
# oneTBB's allocator for the whole process: it keeps freed large blocks for reuse, where glibc
# returns them to the system and every view's images and tables fault in fresh pages (on the
# project's VM that was ~5x the cost of the stereo front end's preparation; docs/perf/speed.md).
target_link_libraries(evgrid PRIVATE -Wl,--push-state,--no-as-needed TBB::tbbmalloc_proxy
                      -Wl,--pop-state)
set_target_properties(evgrid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
