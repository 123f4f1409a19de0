# A separate project that uses an installed hrom: what a user's CMakeLists.txt looks like.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<hrom install prefix> && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(hrom_consumer LANGUAGES CXX)

find_package(hrom 0.1 REQUIRED)

add_executable(hrom_consumer main.cpp)
target_link_libraries(hrom_consumer PRIVATE hrom::hrom)
# hrom_CONFIG_DIR (from hromConfig.cmake): the installed share/hrom/config.
target_compile_definitions(hrom_consumer PRIVATE HROM_CONSUMER_CONFIG_DIR="${hrom_CONFIG_DIR}")
