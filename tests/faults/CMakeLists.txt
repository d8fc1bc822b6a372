# The fault campaign (docs/reliability.md): a preloaded shim that makes the k-th write, fsync or
# rename of a perigran process fail (ENOSPC, EIO) or kills it there, and the tests that drive it.
add_library(perigran_fault_shim MODULE fault_shim.c)
target_link_libraries(perigran_fault_shim PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(perigran_fault_shim PROPERTIES PREFIX "")

add_executable(fault_tests faults_test.cpp)
target_link_libraries(fault_tests PRIVATE perigran_sim GTest::gtest_main)
target_compile_definitions(fault_tests PRIVATE PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PERIGRAN_EXECUTABLE="$<TARGET_FILE:perigran>" PERIGRAN_FAULT_SHIM="$<TARGET_FILE:perigran_fault_shim>")
add_dependencies(fault_tests perigran perigran_fault_shim)
# No TIMEOUT: the campaign is bounded by its count of faults, not by the clock.
gtest_discover_tests(fault_tests DISCOVERY_TIMEOUT 60)
