# libFuzzer targets (configure with CC=clang CXX=clang++ -DTHICKET_FUZZ=ON; README "Reliability").
# ctest -L fuzz runs each for THICKET_FUZZ_SECONDS on its corpus (tests/fuzz/corpus/<target>, kept as
# regression inputs; new finds go to the build folder, not the source tree).
set(THICKET_FUZZ_SECONDS 60 CACHE STRING "seconds per fuzz target under ctest -L fuzz")
foreach(target scene packing contacts)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE thicket_engine)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${target}
    COMMAND sh -c "mkdir -p new_${target} && $<TARGET_FILE:fuzz_${target}> -max_total_time=${THICKET_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10 new_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 3600)
  # the kept corpus, replayed once (no mutation): runs in a fuzz build's plain ctest too
  add_test(NAME fuzz_${target}_corpus COMMAND $<TARGET_FILE:fuzz_${target}> -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
endforeach()
