# The libFuzzer target over the scenario reader, the validator and one planning step.
# scripts/fuzz.sh configures a clang build with -fsanitize=fuzzer-no-link on everything (so the
# library is coverage-instrumented) and with EISP_SANITIZE (address, undefined).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "EISP_FUZZ needs clang: configure with CC=clang CXX=clang++")
endif()
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_compile_options(fuzz_scenario PRIVATE ${EISP_WARNINGS} -fsanitize=fuzzer)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_scenario PRIVATE eisp)
