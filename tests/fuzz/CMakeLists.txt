# libFuzzer targets (a clang build with -DSTONE_FUZZ=ON). Each runs briefly as a CTest test over
# its committed corpus (seeds and regressions) plus a scratch folder for what it discovers;
# `make fuzz` runs each for longer.
set(FUZZ_SECONDS 3 CACHE STRING "Seconds each fuzz target runs under CTest")
foreach(target obj openmesh texture scene pipeline)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE renderer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/found/${target})
  file(MAKE_DIRECTORY ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/crashes)
  add_test(NAME fuzz_${target}
           COMMAND fuzz_${target} -max_total_time=${FUZZ_SECONDS} -timeout=20 -rss_limit_mb=3072
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crashes/${target}-
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
