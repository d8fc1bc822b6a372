# The libFuzzer harnesses, a project of their own built with clang (tests/fuzz/run_fuzzers.sh):
#   cmake -S tests/fuzz/harness -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# Our sources and toml++ (header-only here, so that its parser is instrumented too) are built
# with -fsanitize=fuzzer-no-link,address,undefined; VTK is Debian's library, not instrumented
# (its crashes are still caught; its internal coverage does not guide the fuzzer).
cmake_minimum_required(VERSION 3.20)
project(perigran_fuzz LANGUAGES CXX)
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
