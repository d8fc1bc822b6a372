# The libFuzzer harnesses, a project of their own built with clang (tests/fuzz/run_fuzzers.sh):
#   cmake -S tests/fuzz/harness -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# Our sources and toml++ (header-only here, so that its parser is instrumented too) are built
# with -fsanitize=fuzzer-no-link,address,undefined; VTK is Debian's library, not instrumented
# (its crashes are still caught; its internal coverage does not guide the fuzzer).
cmake_minimum_required(VERSION 3.20)
project(perigran_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzzers need clang++ (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()
get_filename_component(PERIGRAN_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

add_library(fuzz_scene_sources STATIC ${PERIGRAN_SOURCE_DIR}/sim/scene/scene.cpp)
target_include_directories(fuzz_scene_sources PUBLIC ${PERIGRAN_SOURCE_DIR})
target_compile_definitions(fuzz_scene_sources PRIVATE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=1)
target_compile_options(fuzz_scene_sources PRIVATE -fsanitize=fuzzer-no-link ${sanitizers}
  -include ${CMAKE_CURRENT_SOURCE_DIR}/toml_assertions_off.h)

add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE fuzz_scene_sources)
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer ${sanitizers})
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)

add_library(fuzz_frame_sources STATIC ${PERIGRAN_SOURCE_DIR}/render/frame_reader.cpp)
target_include_directories(fuzz_frame_sources PUBLIC ${PERIGRAN_SOURCE_DIR})
target_link_libraries(fuzz_frame_sources PUBLIC VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_options(fuzz_frame_sources PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})

add_executable(fuzz_frame fuzz_frame.cpp)
target_link_libraries(fuzz_frame PRIVATE fuzz_frame_sources)
target_compile_options(fuzz_frame PRIVATE -fsanitize=fuzzer ${sanitizers})
target_link_options(fuzz_frame PRIVATE -fsanitize=fuzzer,address,undefined)

# The engine and the studies' readers, instrumented, for the HDF5 and sweep harnesses.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(hwy REQUIRED)
file(GLOB fuzz_engine_files ${PERIGRAN_SOURCE_DIR}/sim/*/*.cpp)
add_library(fuzz_engine_sources STATIC ${fuzz_engine_files}
  ${PERIGRAN_SOURCE_DIR}/analysis/flux_statistics.cpp ${PERIGRAN_SOURCE_DIR}/analysis/segmented_fit.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/h5_tables.cpp ${PERIGRAN_SOURCE_DIR}/analysis/ensemble.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/run_pool.cpp ${PERIGRAN_SOURCE_DIR}/analysis/sweep_plan.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/sweep_store.cpp ${PERIGRAN_SOURCE_DIR}/analysis/critical_width.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/scaling_collapse.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/plots.cpp ${PERIGRAN_SOURCE_DIR}/analysis/report.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/report_analysis.cpp ${PERIGRAN_SOURCE_DIR}/analysis/report_plots.cpp
  ${PERIGRAN_SOURCE_DIR}/analysis/kymograph.cpp)
target_include_directories(fuzz_engine_sources PUBLIC ${PERIGRAN_SOURCE_DIR})
target_link_libraries(fuzz_engine_sources PUBLIC Eigen3::Eigen HDF5::HDF5 hwy::hwy VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(fuzz_engine_sources PRIVATE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=1 HWY_COMPILE_ONLY_STATIC=1)
target_compile_options(fuzz_engine_sources PRIVATE -fsanitize=fuzzer-no-link ${sanitizers}
  -include ${CMAKE_CURRENT_SOURCE_DIR}/toml_assertions_off.h)

foreach(harness h5 sweep)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE fuzz_engine_sources)
  target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer ${sanitizers})
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(fuzz_${harness} PRIVATE PERIGRAN_FUZZ_TEMPLATES="${PERIGRAN_SOURCE_DIR}/tests/fuzz/templates"
    PERIGRAN_FUZZ_SCENE="${PERIGRAN_SOURCE_DIR}/examples/scenes/paper.toml")
endforeach()

# The PNG reader of `perigran compare`.
find_package(PNG REQUIRED)
add_library(fuzz_png_sources STATIC ${PERIGRAN_SOURCE_DIR}/render/png_io.cpp)
target_include_directories(fuzz_png_sources PUBLIC ${PERIGRAN_SOURCE_DIR})
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED) # png_io.cpp writes through libdeflate
find_library(LIBDEFLATE_LIBRARY NAMES deflate REQUIRED)
target_include_directories(fuzz_png_sources PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
target_link_libraries(fuzz_png_sources PUBLIC PNG::PNG ${LIBDEFLATE_LIBRARY})
target_compile_options(fuzz_png_sources PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})
add_executable(fuzz_png fuzz_png.cpp)
target_link_libraries(fuzz_png PRIVATE fuzz_png_sources)
target_compile_options(fuzz_png PRIVATE -fsanitize=fuzzer ${sanitizers})
target_link_options(fuzz_png PRIVATE -fsanitize=fuzzer,address,undefined)
