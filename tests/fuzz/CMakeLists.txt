# libFuzzer targets (a clang build with -DSTONE_FUZZ=ON). Each runs as a CTest test over its
# committed corpus (seeds and regressions) plus a scratch folder for what it discovers.
# FUZZ_SECONDS = 0 (what `make test` uses): a fixed seed and a fixed number of runs, a few seconds
# each, starting from an emptied scratch folder, so a local run tries the same inputs as CI. FUZZ_SECONDS > 0 (`make fuzz`): that
# long, with a fresh random seed.
set(FUZZ_SECONDS 0 CACHE STRING "Seconds each fuzz target runs; 0 = the short fixed-seed smoke run")
set(smoke_runs_obj 30000)
set(smoke_runs_openmesh 20000)
set(smoke_runs_texture 600)
set(smoke_runs_scene 40000)
set(smoke_runs_pipeline 900)
set(smoke_runs_gltf 20000)
set(smoke_runs_lod 20000)
foreach(target obj openmesh texture scene pipeline gltf lod)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE stone_assets stone_pipeline)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/found/${target})
  file(MAKE_DIRECTORY ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/crashes)
  if(FUZZ_SECONDS GREATER 0)
    set(budget -max_total_time=${FUZZ_SECONDS})
  else()
    set(budget -seed=1 -runs=${smoke_runs_${target}} -max_total_time=60)
    add_test(NAME fuzz_${target}_fresh_scratch
             COMMAND sh -c "rm -rf '${scratch}' && mkdir -p '${scratch}'")
    set_tests_properties(fuzz_${target}_fresh_scratch PROPERTIES LABELS fuzz
                         FIXTURES_SETUP fuzz_${target}_scratch)
  endif()
  add_test(NAME fuzz_${target}
           COMMAND fuzz_${target} ${budget} -timeout=20 -rss_limit_mb=3072
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crashes/${target}-
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 600)
  if(NOT FUZZ_SECONDS GREATER 0)
    set_tests_properties(fuzz_${target} PROPERTIES FIXTURES_REQUIRED fuzz_${target}_scratch)
  endif()
endforeach()
