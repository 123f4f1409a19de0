cmake_minimum_required(VERSION 3.16)
project(hrom VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Thrust-assisted narrow-path walking: HROM model, gait, collocation and Ipopt")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HROM_BUILD_TESTS "Build the Catch2 tests" ON)
option(HROM_BUILD_APPS "Build hrom-walk and the benchmarks" ON)
option(HROM_WERROR "Treat warnings as errors" OFF)
option(HROM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# Debian's Ipopt 3.11 ships no CMake package; its pkg-config flags carry -DHAVE_CSTDDEF,
# without which IpSmartPtr.hpp stops with #error.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Warnings for our own targets only (not for third-party headers, which are SYSTEM).
add_library(hrom_warnings INTERFACE)
target_compile_options(hrom_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${HROM_WERROR}>:-Werror>)
if(HROM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(hrom)
add_library(hrom::hrom ALIAS hrom)
target_include_directories(hrom PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hrom PUBLIC Eigen3::Eigen PkgConfig::IPOPT PRIVATE yaml-cpp $<BUILD_INTERFACE:hrom_warnings>)
target_compile_definitions(hrom PUBLIC
  HROM_VERSION="${PROJECT_VERSION}"
  HROM_SOURCE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
  HROM_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/hrom/config")
add_subdirectory(src)

if(HROM_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(HROM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
