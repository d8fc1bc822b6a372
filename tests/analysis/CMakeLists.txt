add_executable(analysis_tests statistics_test.cpp sweep_cli_test.cpp transition_real_test.cpp
  analyze_input_test.cpp
  output_folder_test.cpp kymograph_test.cpp figure_layout_test.cpp find_wc_test.cpp
  phase_line_test.cpp scaling_collapse_test.cpp)
target_link_libraries(analysis_tests PRIVATE perigran_analysis perigran_render GTest::gtest_main)
find_program(PERIGRAN_MPIRUN NAMES mpirun mpiexec)
set(analysis_test_definitions PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PERIGRAN_EXECUTABLE="$<TARGET_FILE:perigran>")
# The MPI test runs only when perigran was built with MPI (cli/CMakeLists.txt) and mpirun exists.
if(PERIGRAN_MPI AND PERIGRAN_MPIRUN)
  list(APPEND analysis_test_definitions PERIGRAN_MPIRUN="${PERIGRAN_MPIRUN}")
endif()
target_compile_definitions(analysis_tests PRIVATE ${analysis_test_definitions})
add_dependencies(analysis_tests perigran)
# No TIMEOUT: a wall-clock limit would make the verdict depend on the machine and its load.
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60)
