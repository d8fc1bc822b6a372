# perigran_analysis: ensembles, sweeps, the paper's diagnostics (τ, J_st, χ_J), fits and plots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(perigran_analysis
  flux_statistics.cpp
  segmented_fit.cpp
  h5_tables.cpp
  ensemble.cpp
  run_pool.cpp
  sweep_plan.cpp
  sweep_store.cpp
  critical_width.cpp
  plots.cpp
  report.cpp
)
# Headers are included as "analysis/…" through perigran_sim's include directory (sim/).
target_link_libraries(perigran_analysis
  PUBLIC perigran_sim HDF5::HDF5
  PRIVATE tomlplusplus::tomlplusplus PkgConfig::PLPLOT)
