set(PERIGRAN_CLI_SOURCES main.cpp run_command.cpp info_command.cpp paraview_command.cpp bench_command.cpp export_lammps_command.cpp)
if(PERIGRAN_RENDER)
  list(APPEND PERIGRAN_CLI_SOURCES render_command.cpp compare_command.cpp)
endif()
add_executable(perigran ${PERIGRAN_CLI_SOURCES})
target_link_libraries(perigran PRIVATE perigran_sim CLI11::CLI11)
if(PERIGRAN_RENDER)
  target_link_libraries(perigran PRIVATE perigran_render)
  target_compile_definitions(perigran PRIVATE PERIGRAN_HAVE_RENDER)
endif()
# bench's default scene: the paper's, in this source tree.
target_compile_definitions(perigran PRIVATE PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The executable lives at build/perigran, where the scripts and README point.
set_target_properties(perigran PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Ensembles, sweeps and their analysis (analysis/, which links MPI for `perigran sweep` when the
# build found it), the accuracy study (accuracy/).
target_sources(perigran PRIVATE ensemble_command.cpp sweep_command.cpp collect_command.cpp analyze_command.cpp
    accuracy_command.cpp kymograph_command.cpp report_errors.cpp find_wc_command.cpp
    phase_line_command.cpp)
target_link_libraries(perigran PRIVATE perigran_analysis perigran_accuracy)
# The commit and build type in `perigran --version`, refreshed at every build (build_info.cmake).
add_custom_target(perigran_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/build_info.h
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_info.h)
add_dependencies(perigran perigran_build_info)
target_include_directories(perigran PRIVATE ${CMAKE_BINARY_DIR}/generated)
