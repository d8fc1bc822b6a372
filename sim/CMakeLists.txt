add_library(perigran_sim
  scene/scene.cpp
  wall/wall_lattice.cpp
  neighbor/cell_list.cpp
  setup/placement.cpp
  run/simulation.cpp
  run/force_kernels.cpp
  run/preflight.cpp
  io/run_file.cpp
  io/run_layout.cpp
  io/run_follower.cpp
  io/lammps_export.cpp
  io/frame_writer.cpp
  io/vtp_spheres.cpp
  session/run_session.cpp
  session/run_end.cpp
  session/run_start.cpp
  session/output_folder.cpp
  session/folder_lock.cpp
  session/output_estimate.cpp
  session/bench.cpp
  hdf5/file_diagnosis.cpp
  hdf5/checkpoint_group.cpp
  hdf5/h5_checks.cpp
  hdf5/h5_error.cpp
  hdf5/write_flag.cpp
  hdf5/handle.cpp
)
# Its headers are C++20 (concepts): a project that links it compiles them as C++20 too.
target_compile_features(perigran_sim PUBLIC cxx_std_20)
# One include root for the whole tree: "sim/io/run_file.h", "analysis/ensemble.h", "render/...".
target_include_directories(perigran_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:include/perigran>)
target_link_libraries(perigran_sim
  PUBLIC Eigen3::Eigen HDF5::HDF5
  PUBLIC hwy::hwy
  PRIVATE tomlplusplus::tomlplusplus VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# Highway's mode (sim/simd/targets.h) travels with perigran_sim, PUBLIC, so that every target that
# links it (tests, benchmarks, a user's project) compiles the per-target headers the same way:
# - native: one target, the build's -march (static dispatch);
# - portable: every target of targets.h, the CPU's widest chosen at run time.
if(PERIGRAN_NATIVE)
  target_compile_definitions(perigran_sim PUBLIC HWY_COMPILE_ONLY_STATIC=1)
  # A project that links an installed native build compiles perigran's headers for the same
  # instruction set (Highway's static target must be the library's).
  if(PERIGRAN_HAS_MARCH_NATIVE)
    target_compile_options(perigran_sim INTERFACE $<INSTALL_INTERFACE:-march=native>)
  endif()
endif()
target_compile_definitions(perigran_sim PUBLIC HWY_WANT_AVX3_DL=1 HWY_DISABLED_TARGETS=HWY_SSSE3)
