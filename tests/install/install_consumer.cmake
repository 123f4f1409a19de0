# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_SRC=... [-DCONFIG=...] [-DCXX_COMPILER=...] -P install_consumer.cmake
# Installs BUILD_DIR into WORK_DIR/prefix, builds and runs the consumer project against it.
cmake_minimum_required(VERSION 3.16)
foreach(v BUILD_DIR WORK_DIR CONSUMER_SRC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_consumer: -D${v}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()
set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(RUN_TAG install_consumer)
include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")

# 1. Install the build tree.
run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}" --config ${CONFIG})
file(GLOB_RECURSE lib "${prefix}/lib*/libhrom.a")
file(GLOB_RECURSE cfg "${prefix}/lib*/cmake/hrom/hromConfig.cmake")
file(GLOB_RECURSE ver "${prefix}/lib*/cmake/hrom/hromConfigVersion.cmake")
foreach(f "${prefix}/include/hrom/core/dynamics.hpp" "${prefix}/include/hrom/io/config.hpp"
          "${prefix}/bin/hrom-walk" "${prefix}/share/hrom/config/husky_carbon.yaml" "${lib}" "${cfg}" "${ver}")
  if(f STREQUAL "" OR NOT EXISTS "${f}")
    message(FATAL_ERROR "install_consumer: not installed: ${f} (prefix ${prefix})")
  endif()
endforeach()
message(STATUS "installed: ${lib}, ${cfg}")

# 2. Configure, build and run the consumer project against the install tree only.
set(cxx)
if(CXX_COMPILER)
  set(cxx "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S "${CONSUMER_SRC}" -B "${WORK_DIR}/consumer-build"
    -DCMAKE_BUILD_TYPE=${CONFIG} "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON ${cxx}
    "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
run("building the consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer-build" --config ${CONFIG})
file(GLOB_RECURSE exe "${WORK_DIR}/consumer-build/hrom_consumer" "${WORK_DIR}/consumer-build/hrom_consumer.exe")
if(NOT exe)
  message(FATAL_ERROR "install_consumer: the consumer program was not built")
endif()
list(GET exe 0 exe)
run("running the consumer" "${exe}")
message(STATUS "consumer: ${run_out}")
if(NOT run_out MATCHES "p_ddot_z = -8\\.900909")
  message(FATAL_ERROR "install_consumer: unexpected consumer output: ${run_out}")
endif()

# 3. A version the package does not satisfy (SameMajorVersion) must not be found.
file(WRITE "${WORK_DIR}/badversion/CMakeLists.txt"
  "cmake_minimum_required(VERSION 3.16)\nproject(v LANGUAGES NONE)\nfind_package(hrom 1.0 QUIET)\n"
  "if(hrom_FOUND)\n  message(FATAL_ERROR \"hrom 1.0 found\")\nendif()\n")
run("the version check" ${CMAKE_COMMAND} -S "${WORK_DIR}/badversion" -B "${WORK_DIR}/badversion-build"
    "-DCMAKE_PREFIX_PATH=${prefix}")

# 4. The installed hrom-walk, run from another folder, finds its default config; and the
#    installed config file loads (HROM_CONFIG_DIR pointing at share/hrom/config).
set(ENV{HROM_CONFIG_DIR} "")
run("installed hrom-walk (default config)" "${prefix}/bin/hrom-walk" --duration 0.2 --quiet --summary
    --output "${WORK_DIR}/walk_default.csv")
if(NOT run_out MATCHES "\"fell\":false")
  message(FATAL_ERROR "install_consumer: installed hrom-walk: unexpected summary: ${run_out}")
endif()
set(ENV{HROM_CONFIG_DIR} "${prefix}/share/hrom/config")
run("installed hrom-walk (installed config)" "${prefix}/bin/hrom-walk" --duration 0.2 --quiet --summary
    --output "${WORK_DIR}/walk_installed_config.csv")

# 5. The components: a project that asks for the collocation alone gets hrom::core and
#    hrom::collocation, and hromConfig.cmake looks for neither yaml-cpp nor hrom::hrom; an
#    unknown component is refused by name. No exported link list names an empty
#    generator expression (a private build-tree target leaves `$<LINK_ONLY:>` behind).
file(WRITE "${WORK_DIR}/components/CMakeLists.txt" [=[
cmake_minimum_required(VERSION 3.16)
project(components LANGUAGES CXX)
find_package(hrom 0.1 REQUIRED COMPONENTS collocation)
foreach(t hrom::core hrom::collocation)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "components: ${t} not defined")
  endif()
endforeach()
if(TARGET hrom::hrom OR DEFINED yaml-cpp_DIR OR yaml-cpp_FOUND)
  message(FATAL_ERROR "components: asking for the collocation found hrom::hrom or yaml-cpp")
endif()
get_target_property(links hrom::collocation INTERFACE_LINK_LIBRARIES)
message(STATUS "hrom::collocation links: ${links}")
find_package(hrom 0.1 QUIET COMPONENTS planner)
if(hrom_FOUND)
  message(FATAL_ERROR "components: an unknown component was accepted")
endif()
message(STATUS "components: ${hrom_NOT_FOUND_MESSAGE}")
]=])
run("a consumer of the collocation alone" ${CMAKE_COMMAND} -S "${WORK_DIR}/components"
    -B "${WORK_DIR}/components-build" "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
if(run_out MATCHES "hrom::collocation links: [^\n]*yaml")
  message(FATAL_ERROR "install_consumer: hrom::collocation links yaml-cpp:\n${run_out}")
endif()
if(NOT run_out MATCHES "no component 'planner'")
  message(FATAL_ERROR "install_consumer: the unknown component's message is missing:\n${run_out}")
endif()
file(GLOB exported "${prefix}/lib*/cmake/hrom/hrom*Targets*.cmake")
foreach(f IN LISTS exported)
  file(READ "${f}" text)
  if(text MATCHES "\\$<[A-Z_]+:>")
    message(FATAL_ERROR "install_consumer: ${f} has an empty generator expression")
  endif()
endforeach()
message(STATUS "install_consumer: ok")
