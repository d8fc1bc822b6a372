# The accuracy study: its measurements against analytic values, and `perigran accuracy --tiny`.
add_executable(accuracy_tests accuracy_test.cpp)
target_link_libraries(accuracy_tests PRIVATE perigran_accuracy perigran_render GTest::gtest_main)
target_compile_definitions(accuracy_tests PRIVATE PERIGRAN_EXECUTABLE="$<TARGET_FILE:perigran>")
add_dependencies(accuracy_tests perigran)
gtest_discover_tests(accuracy_tests DISCOVERY_TIMEOUT 60)
