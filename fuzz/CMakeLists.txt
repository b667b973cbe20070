# libFuzzer targets, one per reader of a user-supplied file (docs/reliability.md, "Fuzzing").
# Built only with EVG_FUZZ=ON (scripts/fuzz configures build/fuzz with clang); each links
# libFuzzer's main and lands in build/fuzz/fuzz/.
add_library(evg_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(evg_fuzz_input PUBLIC evg::core PRIVATE evg::warnings)

# evg_fuzzer(NAME LIBS...): fuzz/NAME_fuzzer.cpp as the executable fuzz_NAME.
function(evg_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(fuzz_${name} PRIVATE evg::warnings evg_fuzz_input ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  list(APPEND EVG_FUZZERS fuzz_${name})
  set(EVG_FUZZERS ${EVG_FUZZERS} PARENT_SCOPE)
endfunction()

evg_fuzzer(scene evg::sim)
evg_fuzzer(dataset evg::io)
evg_fuzzer(grid evg::io)
evg_fuzzer(ranges evg::io)
evg_fuzzer(calibration evg::io)
evg_fuzzer(model evg::evidence)
add_custom_target(fuzzers DEPENDS ${EVG_FUZZERS})
