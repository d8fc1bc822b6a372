cmake_minimum_required(VERSION 3.20)
# The version is written once, in sim/version.h; kVersion there must spell the same numbers.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/sim/version.h PERIGRAN_VERSION_LINES
     REGEX "^#define PERIGRAN_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$|kVersion = ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "PERIGRAN_VERSION_${part} ([0-9]+)" _ "${PERIGRAN_VERSION_LINES}")
  set(PERIGRAN_VERSION_${part} ${CMAKE_MATCH_1})
endforeach()
set(PERIGRAN_VERSION ${PERIGRAN_VERSION_MAJOR}.${PERIGRAN_VERSION_MINOR}.${PERIGRAN_VERSION_PATCH})
if(NOT PERIGRAN_VERSION_LINES MATCHES "kVersion = \"${PERIGRAN_VERSION}\"")
  message(FATAL_ERROR "sim/version.h: kVersion does not read ${PERIGRAN_VERSION}, as its PERIGRAN_VERSION_* macros do")
endif()
project(perigran VERSION ${PERIGRAN_VERSION} LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(PERIGRAN_RENDER "Build the OSMesa renderer (render/)" ON)
option(PERIGRAN_TESTS "Build the GoogleTest suite" ON)
option(PERIGRAN_PLOTS "Draw the figures of analyze and accuracy with PLplot (when found)" ON)
option(PERIGRAN_MPI "Let perigran sweep run under mpirun (when MPI is found)" ON)
option(PERIGRAN_PYTHON "Build the Python module perigran (when pybind11 and Python's headers are found)" ON)
option(PERIGRAN_NATIVE "Compile for this machine's instruction set (-march=native); OFF for binaries that run on any x86-64" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(hwy REQUIRED) # Highway: the vector passes of the neighbour search
find_package(CLI11 REQUIRED)
# Only the XML readers/writers: VTK's rendering modules bring libGL, which must not share a
# process with libOSMesa.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(benchmark QUIET)
# Optional: without PLplot the studies write their tables and reports but no figures, and say so;
# without MPI, sweeps run their points as local processes only.
if(PERIGRAN_PLOTS)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
  endif()
  if(NOT PLPLOT_FOUND)
    message(WARNING "PLplot not found (Debian: libplplot-dev): analyze and accuracy will write no figures")
    set(PERIGRAN_PLOTS OFF)
  endif()
endif()
if(PERIGRAN_MPI)
  find_package(MPI COMPONENTS C QUIET)
  if(NOT MPI_C_FOUND)
    message(STATUS "MPI not found: perigran sweep runs its points as local processes only")
    set(PERIGRAN_MPI OFF)
  endif()
endif()

add_compile_options(-Wall -Wextra)
# No fused multiply-adds: the compiler may not contract a*b + c into one rounding, so a native build
# computes what the portable one does (the golden outputs are the same bytes with either on this
# project's machine, AVX-512), only faster.
add_compile_options(-ffp-contract=off)
# `#pragma omp simd` on the neighbour loop's law pass (sim/contact/contact_forces.h): the vector
# hints of OpenMP without its runtime. sqrt may not set errno, so it is one instruction that
# vectorises (the same correctly rounded result; no code here reads errno after a math call).
add_compile_options(-fopenmp-simd -fno-math-errno)
if(PERIGRAN_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native PERIGRAN_HAS_MARCH_NATIVE)
  if(PERIGRAN_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  else()
    message(WARNING "the compiler does not take -march=native: building for the baseline instruction set")
  endif()
endif()

# The Python module links the static libraries into a shared object: they are compiled as
# position-independent code (on x86-64 the step loop runs as fast; docs/speed-history.md).
if(PERIGRAN_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# The layers, each a folder and a library (ARCHITECTURE.md): the engine, the studies that drive
# it, the renderer that reads its outputs, and the command line over all of them.
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(accuracy)
if(PERIGRAN_RENDER AND NOT EXISTS ${PROJECT_SOURCE_DIR}/render/CMakeLists.txt)
  set(PERIGRAN_RENDER OFF)
endif()
if(PERIGRAN_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(cli)
include(GNUInstallDirs)
if(PERIGRAN_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/install.cmake) # cmake --install: perigran, the headers, perigranConfig.cmake

if(PERIGRAN_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
