# Sanitizer and fuzzing builds (docs/reliability.md). Both instrument every target, so they
# are set before the libraries are added.
#
# EVG_SANITIZE: a -fsanitize= list for `scripts/test --sanitize` (build/asan: address,undefined;
# build/tsan: thread). UBSan stops at its first report, so a finding fails the test it is in.
set(EVG_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined or thread")
if(EVG_SANITIZE)
  add_compile_options(-fsanitize=${EVG_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${EVG_SANITIZE})
  if(EVG_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

# EVG_FUZZ: the libFuzzer targets under fuzz/ (clang only; scripts/fuzz configures build/fuzz).
# The libraries get coverage instrumentation (fuzzer-no-link) and ASan + UBSan; only the
# fuzz targets link libFuzzer's main.
option(EVG_FUZZ "Build the libFuzzer targets under fuzz/ (clang)" OFF)
if(EVG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EVG_FUZZ needs clang (scripts/fuzz uses clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
