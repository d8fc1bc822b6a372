include(GoogleTest)
add_executable(sim_tests
  sim/scene_test.cpp
  sim/wall_lattice_test.cpp
  sim/contact_test.cpp
  sim/crossings_test.cpp
  sim/simulation_test.cpp
  sim/outputs_test.cpp
  sim/lanes_test.cpp
  sim/neighbor_test.cpp
  sim/vector_passes_test.cpp
  sim/run_messages_test.cpp
  sim/effects_test.cpp
  sim/stability_test.cpp
  sim/stop_when_test.cpp
  sim/export_lammps_test.cpp
  sim/cli_messages_test.cpp
  sim/golden_outputs_test.cpp
  sim/contact_law_test.cpp
  sim/hertz_test.cpp
  sim/wall_power_test.cpp
  sim/run_session_test.cpp
  sim/integrator_test.cpp
  sim/fields_test.cpp
  sim/paraview_view_test.cpp
  sim/vtp_spheres_test.cpp
  sim/diagnostics_test.cpp
)
target_link_libraries(sim_tests PRIVATE perigran_sim GTest::gtest_main VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(sim_tests PRIVATE PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PERIGRAN_EXECUTABLE="$<TARGET_FILE:perigran>")
add_dependencies(sim_tests perigran)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60)
if(PERIGRAN_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(analysis)
add_subdirectory(accuracy)
add_subdirectory(fuzz)
add_subdirectory(faults)

# The include rules of ARCHITECTURE.md's layer table, checked against every source file.
add_test(NAME Architecture.IncludeLayers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py
         ${PROJECT_SOURCE_DIR})

# tests/probe.h on a pvbatch that is on PATH but cannot import paraview.simple: the ParaView test
# is skipped with the probe's reason (77: /usr/bin/python3, which plays that pvbatch, does not run).
add_test(NAME Probe.BrokenPvbatchSkipsTheParaviewTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim/broken_pvbatch_test.sh $<TARGET_FILE:sim_tests>)
set_tests_properties(Probe.BrokenPvbatchSkipsTheParaviewTest PROPERTIES SKIP_RETURN_CODE 77)
# scripts/install-deps against fake dpkg-query, apt-get and sudo (nothing is installed): the
# python3-paraview conflict is named before apt-get runs, apt's failures are named after its output.
add_test(NAME InstallDeps.NamesTheParaviewConflictAndAptFailures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/install_deps_test.sh ${PROJECT_SOURCE_DIR}/scripts/install-deps)
add_subdirectory(python)
