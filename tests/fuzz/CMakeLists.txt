# The committed corpus replayed through the ordinary build (no clang needed).
add_executable(fuzz_corpus_tests corpus_test.cpp)
target_link_libraries(fuzz_corpus_tests PRIVATE perigran_sim perigran_analysis GTest::gtest_main)
target_include_directories(fuzz_corpus_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/harness)
target_compile_definitions(fuzz_corpus_tests PRIVATE PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PERIGRAN_RENDER)
  target_link_libraries(fuzz_corpus_tests PRIVATE perigran_render)
  target_compile_definitions(fuzz_corpus_tests PRIVATE PERIGRAN_HAVE_RENDER)
endif()
gtest_discover_tests(fuzz_corpus_tests DISCOVERY_TIMEOUT 60)

# A short fuzz run of the scene parser and the frame reader in the test suite: the harnesses are
# built with clang into <build>-fuzz (build/ -> build-fuzz/), then each runs a fixed number of
# inputs from a fixed seed over the committed corpus, so that the same commit gets the same verdict
# on any machine under any load (seconds each: docs/fuzzing.md). Longer, time-bounded
# explorations are for someone to run on purpose: tests/fuzz/run_fuzzers.sh --seconds N. Without clang the build test
# fails with a banner (run_fuzzers.sh).
set(PERIGRAN_FUZZ_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.sh)
set(PERIGRAN_FUZZ_BUILD ${CMAKE_BINARY_DIR}-fuzz)
add_test(NAME fuzz.build COMMAND bash ${PERIGRAN_FUZZ_SCRIPT} --build ${PERIGRAN_FUZZ_BUILD} --build-only)
add_test(NAME fuzz.scene_parser COMMAND bash ${PERIGRAN_FUZZ_SCRIPT} --build ${PERIGRAN_FUZZ_BUILD} --only scene --runs 40000)
add_test(NAME fuzz.frame_reader COMMAND bash ${PERIGRAN_FUZZ_SCRIPT} --build ${PERIGRAN_FUZZ_BUILD} --only frame --runs 4000)
add_test(NAME fuzz.sweep_reader COMMAND bash ${PERIGRAN_FUZZ_SCRIPT} --build ${PERIGRAN_FUZZ_BUILD} --only sweep --runs 10000)
add_test(NAME fuzz.png_reader COMMAND bash ${PERIGRAN_FUZZ_SCRIPT} --build ${PERIGRAN_FUZZ_BUILD} --only png --runs 20000)
add_test(NAME fuzz.h5_readers COMMAND bash ${PERIGRAN_FUZZ_SCRIPT} --build ${PERIGRAN_FUZZ_BUILD} --only h5 --runs 1500)
# No TIMEOUT: a wall-clock limit would make the verdict depend on the machine and its load (the h5
# run, the longest, takes about a minute: docs/fuzzing.md). An input that never ends shows as a
# test that never ends, on every machine.
set_tests_properties(fuzz.build PROPERTIES FIXTURES_SETUP perigran_fuzzers LABELS fuzz)
set_tests_properties(fuzz.scene_parser fuzz.frame_reader fuzz.sweep_reader fuzz.png_reader fuzz.h5_readers PROPERTIES
  FIXTURES_REQUIRED perigran_fuzzers LABELS fuzz)
