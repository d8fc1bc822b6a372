# A project outside perigran that uses its engine through the installed CMake package:
#   cmake --install BUILD --prefix PREFIX
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build consumer-build
#   consumer-build/consumer examples/scenes/paper.toml
cmake_minimum_required(VERSION 3.20)
project(perigran_consumer LANGUAGES C CXX)
find_package(perigran 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE perigran::sim)
