cmake_minimum_required(VERSION 3.20)
project(perigran VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(PERIGRAN_RENDER "Build the OSMesa renderer (render/)" ON)
option(PERIGRAN_TESTS "Build the GoogleTest suite" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Only the XML readers/writers: VTK's rendering modules bring libGL, which must not share a
# process with libOSMesa.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(benchmark QUIET)

add_compile_options(-Wall -Wextra)

add_subdirectory(sim)
if(PERIGRAN_RENDER AND NOT EXISTS ${PROJECT_SOURCE_DIR}/render/CMakeLists.txt)
  set(PERIGRAN_RENDER OFF)
endif()
if(PERIGRAN_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(cli)

if(PERIGRAN_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
