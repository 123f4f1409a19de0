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
option(HROM_BUILD_APPS "Build hrom-walk" ON)
option(HROM_BUILD_BENCHMARKS "Build the benchmark programs (with the apps)" ON)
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
# std::thread (the collocation's derivative threads, collocation/parallel.hpp).
find_package(Threads REQUIRED)
target_link_libraries(hrom PUBLIC Threads::Threads)
# dlopen: whether the HSL library an Ipopt linear_solver option needs is there (ipopt_adapter.cpp).
target_link_libraries(hrom PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(hrom PUBLIC
  HROM_VERSION="${PROJECT_VERSION}"
  HROM_SOURCE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
  HROM_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/hrom/config")
# default_config_path(): programs inside this build tree read the source tree's config
# before an installed one (io/config.cpp, config_search_order()).
target_compile_definitions(hrom PRIVATE HROM_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_subdirectory(src)

if(HROM_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(HROM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ==== install and export ====================================================
# `cmake --install build --prefix P` puts:
#   P/include/hrom/...                      the headers
#   P/lib/libhrom.a                         the library, exported as hrom::hrom
#   P/bin/hrom-walk                         the CLI (its install rule is in apps/)
#   P/share/hrom/config/*.yaml              the parameter files
#   P/lib/cmake/hrom/hromConfig.cmake       find_package(hrom) support, with
#   P/lib/cmake/hrom/hromConfigVersion.cmake  (SameMajorVersion) and hromTargets.cmake
# A separate project then does find_package(hrom) and links hrom::hrom (see
# docs/development.md, "Installing and linking", and tests/install/).
include(CMakePackageConfigHelpers)
set(HROM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/hrom" CACHE STRING
    "Where hromConfig.cmake is installed, relative to the prefix")
set(HROM_INSTALL_CONFIG_SUBDIR "${CMAKE_INSTALL_DATADIR}/hrom/config")
set(HROM_EIGEN_MIN_VERSION 3.4)
set_target_properties(hrom PROPERTIES EXPORT_NAME hrom)
# Consumers compile hrom's headers as C++17 too (CMAKE_CXX_STANDARD does not travel).
target_compile_features(hrom PUBLIC cxx_std_17)
# The config-folder definitions name this machine's source tree and the configure-time
# prefix: they stay for the build tree (tests, apps) and are left out of the installed
# target, whose consumers get HROM_VERSION only (libhrom.a has the folders compiled in).
get_target_property(_hrom_idefs hrom INTERFACE_COMPILE_DEFINITIONS)
set(_hrom_idefs_exported)
if(NOT _hrom_idefs)
  set(_hrom_idefs)
endif()
foreach(_d IN LISTS _hrom_idefs)
  if(_d MATCHES "^HROM_(SOURCE|INSTALL)_CONFIG_DIR=")
    list(APPEND _hrom_idefs_exported "$<BUILD_INTERFACE:${_d}>")
  else()
    list(APPEND _hrom_idefs_exported "${_d}")
  endif()
endforeach()
set_property(TARGET hrom PROPERTY INTERFACE_COMPILE_DEFINITIONS "${_hrom_idefs_exported}")
install(TARGETS hrom EXPORT hromTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/hrom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
file(GLOB HROM_CONFIG_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/config/*.yaml")
install(FILES ${HROM_CONFIG_FILES} DESTINATION ${HROM_INSTALL_CONFIG_SUBDIR})
install(EXPORT hromTargets NAMESPACE hrom:: DESTINATION ${HROM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/hromConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/hromConfig.cmake"
  INSTALL_DESTINATION ${HROM_INSTALL_CMAKEDIR}
  PATH_VARS HROM_INSTALL_CONFIG_SUBDIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/hromConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/hromConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/hromConfigVersion.cmake"
        DESTINATION ${HROM_INSTALL_CMAKEDIR})
# ==== end of install and export ===============================================
