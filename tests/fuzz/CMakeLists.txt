# libFuzzer targets (tests/fuzz/README.md). Each also runs as a short ctest smoke test on
# its seed corpus, so the targets build and run in CI; the long runs are by hand.
set(HPSIM_FUZZ_SMOKE_SECONDS 10 CACHE STRING "seconds each fuzz target runs under ctest")
foreach(target units expression netlist study)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE hpsim)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE HPSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME Fuzz.${target}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${target}> ${target}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz/work ${HPSIM_FUZZ_SMOKE_SECONDS})
  set_tests_properties(Fuzz.${target} PROPERTIES TIMEOUT 600)
endforeach()
