add_library(perigran_sim
  scene/scene.cpp
  wall/wall_lattice.cpp
  wall/smooth_wall.cpp
  neighbor/cell_list.cpp
  contact/pair_search.cpp
  simd/vector_target.cpp
  setup/placement.cpp
  run/simulation.cpp
  run/preflight.cpp
  io/run_file.cpp
  io/frame_writer.cpp
  io/vtp_spheres.cpp
  session/run_session.cpp
  hdf5/file_diagnosis.cpp
  hdf5/checkpoint_group.cpp
  hdf5/h5_checks.cpp
)
# One include root for the whole tree: "sim/io/run_file.h", "analysis/ensemble.h", "render/...".
target_include_directories(perigran_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(perigran_sim
  PUBLIC Eigen3::Eigen HDF5::HDF5
  PUBLIC hwy::hwy
  PRIVATE tomlplusplus::tomlplusplus VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# Highway's static dispatch: the vector passes use the instruction set the build targets
# (-march=native by default, the x86-64 baseline with PERIGRAN_NATIVE=OFF), with no runtime choice.
# PUBLIC, so that every target linking perigran_sim (tests, benchmarks, a user's project) compiles
# sim/simd/lanes.h in the same mode; lanes.h also sets it itself.
target_compile_definitions(perigran_sim PUBLIC HWY_COMPILE_ONLY_STATIC=1)
