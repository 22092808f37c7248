# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.20)
project(Obscura VERSION 0.3.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Installed binaries find the installed libraries without LD_LIBRARY_PATH.
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/lib")

option(OBSCURA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OBSCURA_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)

# Robustness builds (docs/robustness.md), each in its own build folder:
#  OBSCURA_SANITIZE=ON  ASan + UBSan for every target (gcc or clang): build-asan, tools/test.sh's
#                       OBSCURA_ASAN=1 subset;
#  OBSCURA_FUZZ=ON      libFuzzer targets in fuzz/ (clang only: CC=clang CXX=clang++), build-fuzz;
#                       the libraries are instrumented too; apps, tests and benchmarks are skipped.
option(OBSCURA_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(OBSCURA_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(OBSCURA_SANITIZE OR OBSCURA_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OBSCURA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OBSCURA_FUZZ needs clang (configure with CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(OBSCURA_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(OBSCURA_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Order matters: TBB's own config first, then OpenVDB's find module (else TBB::tbb is defined twice).
find_package(TBB CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")
find_package(OpenVDB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d ml)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)
# `mpirun -np K obscura batch` (docs/cluster.md): on when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
option(OBSCURA_MPI "Distributed obscura batch over MPI ranks" ${MPI_CXX_FOUND})
if(OBSCURA_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "OBSCURA_MPI=ON but MPI (C++) was not found: install libopenmpi-dev or set OBSCURA_MPI=OFF")
endif()

include(cmake/ObscuraHelpers.cmake)

add_subdirectory(src)
if(OBSCURA_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(apps)
endif()
include(cmake/ReportAssets.cmake)

if(OBSCURA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(OBSCURA_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

# Installed package: find_package(Obscura) gives Obscura::core, Obscura::synth, ...
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION include)
install(EXPORT ObscuraTargets NAMESPACE Obscura:: DESTINATION lib/cmake/Obscura)
configure_package_config_file(cmake/ObscuraConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfig.cmake" INSTALL_DESTINATION lib/cmake/Obscura)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfigVersion.cmake" DESTINATION lib/cmake/Obscura)
