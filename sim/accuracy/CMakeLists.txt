# perigran_accuracy: the accuracy-versus-cost study behind `perigran accuracy` (PLplot for its plot).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PERIGRAN_ACCURACY_PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(perigran_accuracy accuracy_study.cpp accuracy_report.cpp)
target_include_directories(perigran_accuracy PUBLIC ${PROJECT_SOURCE_DIR}/sim)
target_link_libraries(perigran_accuracy PUBLIC perigran_sim PRIVATE PkgConfig::PERIGRAN_ACCURACY_PLPLOT)
