# One warnings target that every evgrid target links privately.
add_library(evg_warnings INTERFACE)
add_library(evg::warnings ALIAS evg_warnings)
target_compile_options(evg_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                                               -Wno-unused-parameter)
# Release builds favour speed on the CI's x86-64 cores without tying binaries to one CPU.
set(EVG_OPT_FLAGS -O3 -fno-math-errno)

# evg_module(NAME SOURCES... DEPS ...): a library with include/ public and src/ private.
function(evg_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT M_SOURCES)
    message(STATUS "evg::${name}: no sources yet, not built")
    return()
  endif()
  add_library(evg_${name} STATIC ${M_SOURCES})
  add_library(evg::${name} ALIAS evg_${name})
  target_include_directories(evg_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(evg_${name} PUBLIC ${M_PUBLIC} PRIVATE evg::warnings ${M_PRIVATE})
  target_compile_options(evg_${name} PRIVATE $<$<CONFIG:Release>:${EVG_OPT_FLAGS}>)
endfunction()
