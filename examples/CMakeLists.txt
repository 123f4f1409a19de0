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

# Each library brings the headers, C++17 and its own dependencies along: hrom::hrom
# everything (Eigen, Ipopt, threads, yaml-cpp), hrom::collocation the transcription and
# its solver (Eigen, Ipopt, threads). A program of the collocation alone can ask for just
# that: find_package(hrom 0.1 REQUIRED COMPONENTS collocation).
foreach(example simulate_walk step_walk dynamics_jacobian)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE hrom::hrom)
endforeach()
add_executable(custom_ocp custom_ocp.cpp)
target_link_libraries(custom_ocp PRIVATE hrom::collocation)
