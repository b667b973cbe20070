# One warnings target that every evgrid target links privately.
add_library(evg_warnings INTERFACE)
add_library(evg::warnings ALIAS evg_warnings)
# -Wshadow=local is GCC's; clang (the fuzzing build) has no such option.
target_compile_options(evg_warnings INTERFACE -Wall -Wextra -Wpedantic
                                               $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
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
  # For the architecture check (evg_write_dependencies) and for tests that see the internals.
  set_property(GLOBAL APPEND PROPERTY EVG_MODULES ${name})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(evg_${name} PROPERTIES EVG_FOLDER "${folder}"
                        EVG_INTERNAL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src)
endfunction()

# evg_sees_internals(TARGET LIB...): a test or benchmark that compares LIB's fast kernels with
# their reference versions may include LIB's private src/ headers.
function(evg_sees_internals target)
  foreach(lib ${ARGN})
    get_target_property(dir evg_${lib} EVG_INTERNAL_DIR)
    target_include_directories(${target} PRIVATE ${dir})
  endforeach()
endfunction()

# evg_write_dependencies(FILE TARGETS...): one line per library and per named target:
# name, folder, and the libraries it links directly, for scripts/check-architecture.
function(evg_write_dependencies file)
  get_property(modules GLOBAL PROPERTY EVG_MODULES)
  set(lines "")
  foreach(m ${modules})
    get_target_property(folder evg_${m} EVG_FOLDER)
    string(APPEND lines "evg::${m}\t${folder}\t$<JOIN:$<TARGET_PROPERTY:evg_${m},LINK_LIBRARIES>, >\n")
  endforeach()
  foreach(t ${ARGN})
    string(APPEND lines "${t}\t\t$<JOIN:$<TARGET_PROPERTY:${t},LINK_LIBRARIES>, >\n")
  endforeach()
  file(GENERATE OUTPUT ${file} CONTENT "${lines}")
endfunction()
