add_library(perigran_sim
  scene/scene.cpp
  wall/wall_lattice.cpp
  neighbor/cell_list.cpp
  setup/placement.cpp
  run/simulation.cpp
  run/preflight.cpp
  io/run_file.cpp
  io/vtk_frames.cpp
  io/checkpoint.cpp
  io/file_diagnosis.cpp
)
# One include root for the whole tree: "sim/io/run_file.h", "analysis/ensemble.h", "render/...".
target_include_directories(perigran_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(perigran_sim
  PUBLIC Eigen3::Eigen HDF5::HDF5
  PRIVATE tomlplusplus::tomlplusplus VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
