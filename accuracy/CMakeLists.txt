# perigran_accuracy: the accuracy-versus-cost study behind `perigran accuracy`. It drives the
# engine in-process (sim/run) and draws its figure with PLplot when the build found it.
add_library(perigran_accuracy accuracy_study.cpp accuracy_report.cpp)
target_link_libraries(perigran_accuracy PUBLIC perigran_sim perigran_analysis)
if(PERIGRAN_PLOTS)
  target_link_libraries(perigran_accuracy PRIVATE PkgConfig::PLPLOT)
  target_compile_definitions(perigran_accuracy PRIVATE PERIGRAN_HAVE_PLPLOT)
endif()
