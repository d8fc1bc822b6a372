# perigran_analysis: ensembles, sweeps, the paper's diagnostics (τ, J_st, χ_J), fits and plots.
# It runs `perigran run` as child processes and reads their run.h5; it never links the engine's
# step loop. PLplot draws the report's figures when the build found it (PERIGRAN_PLOTS); MPI runs
# `perigran sweep` under mpirun when the build found it (PERIGRAN_MPI, sweep_runner.cpp).
add_library(perigran_analysis
  flux_statistics.cpp
  segmented_fit.cpp
  h5_tables.cpp
  ensemble.cpp
  run_pool.cpp
  sweep_plan.cpp
  sweep_store.cpp
  file_kind.cpp
  transport_cost.cpp
  file_info.cpp
  study_folder.cpp
  sweep_runner.cpp
  critical_width.cpp
  scaling_collapse.cpp
  find_wc.cpp
  phase_line.cpp
  plots.cpp
  kymograph.cpp
  report.cpp
  report_analysis.cpp
  report_plots.cpp
  run_analysis.cpp
)
target_link_libraries(perigran_analysis
  PUBLIC perigran_sim HDF5::HDF5
  PRIVATE tomlplusplus::tomlplusplus)
if(PERIGRAN_PLOTS)
  target_link_libraries(perigran_analysis PRIVATE PkgConfig::PLPLOT)
  target_compile_definitions(perigran_analysis PRIVATE PERIGRAN_HAVE_PLPLOT)
endif()
if(PERIGRAN_MPI)
  target_link_libraries(perigran_analysis PRIVATE MPI::MPI_C)
  # The C API only (OpenMPI would otherwise pull in its deprecated C++ bindings).
  set_source_files_properties(sweep_runner.cpp PROPERTIES COMPILE_DEFINITIONS
    "PERIGRAN_HAVE_MPI;OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX")
endif()
