# cmake --install: the perigran command, the libraries perigran::sim, perigran::analysis and
# perigran::render (static), their headers under include/perigran, and a CMake package
# (perigranConfig.cmake, perigranConfigVersion.cmake, perigranTargets.cmake) so that another
# project can `find_package(perigran 0.1 REQUIRED)` and link perigran::sim. examples/consumer is
# such a project; CI builds it against an install into a temporary prefix.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PERIGRAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/perigran)
set(PERIGRAN_INSTALLED_TARGETS perigran_sim perigran_analysis)
set_target_properties(perigran_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(perigran_analysis PROPERTIES EXPORT_NAME analysis)
if(PERIGRAN_RENDER)
  list(APPEND PERIGRAN_INSTALLED_TARGETS perigran_render perigran_osmesa)
  set_target_properties(perigran_render PROPERTIES EXPORT_NAME render)
  set_target_properties(perigran_osmesa PROPERTIES EXPORT_NAME osmesa)
endif()

install(TARGETS perigran RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${PERIGRAN_INSTALLED_TARGETS} EXPORT perigranTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/perigran)
# The headers keep their folders: a consumer writes #include "sim/run/simulation.h", as perigran does.
install(FILES sim/version.h sim/number_text.h sim/wave_direction.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/perigran/sim)
foreach(folder sim analysis render)
  if(folder STREQUAL "render" AND NOT PERIGRAN_RENDER)
    continue()
  endif()
  install(DIRECTORY ${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/perigran/${folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT perigranTargets NAMESPACE perigran:: DESTINATION ${PERIGRAN_CMAKE_DIR})

configure_package_config_file(cmake/perigranConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/perigranConfig.cmake INSTALL_DESTINATION ${PERIGRAN_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/perigranConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/perigranConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/perigranConfigVersion.cmake
        DESTINATION ${PERIGRAN_CMAKE_DIR})
