# hrom's examples: small programs to copy from, built against an installed hrom.
#
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<hrom's install prefix>
#   cmake --build build-examples
#   build-examples/simulate_walk terrain.width=0.2
#
# A project of its own: this is all a program that uses hrom needs in its CMakeLists.txt.
cmake_minimum_required(VERSION 3.16)
project(hrom_examples LANGUAGES CXX)

find_package(hrom 0.1 REQUIRED)

# hrom::hrom brings the headers, C++17, Eigen, Ipopt and the threads library along.
foreach(example simulate_walk dynamics_jacobian custom_ocp)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE hrom::hrom)
endforeach()
