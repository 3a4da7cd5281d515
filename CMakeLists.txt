cmake_minimum_required(VERSION 3.22)
project(tamale VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Turbomachinery AeroMechanics, Arbitrary Lagrangian-Eulerian")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TAMALE_NATIVE "Compile with -O3 -march=native (this machine only; off in CI)" OFF)
option(TAMALE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAMALE_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(TAMALE_BUILD_SOLVER "Build solver/ (helpers working on post/ or render/ alone may switch it off)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings and optimisation as INTERFACE targets, linked by each of our targets (no global flags).
add_library(tamale_warnings INTERFACE)
target_compile_options(tamale_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion)
add_library(tamale::warnings ALIAS tamale_warnings)

add_library(tamale_options INTERFACE)
target_compile_features(tamale_options INTERFACE cxx_std_20)
# No fused multiply-add contraction: the scalar and the vectorised kernels (solver/lagrange/simd_pack.hpp) round
# alike, so results do not depend on the instruction set. (The portable x86-64 build has no FMA to contract.)
target_compile_options(tamale_options INTERFACE -ffp-contract=off)
if(TAMALE_NATIVE)
  target_compile_options(tamale_options INTERFACE -O3 -march=native)
endif()
target_include_directories(tamale_options INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_library(tamale::options ALIAS tamale_options)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/tamale_version.hpp @ONLY)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

if(TAMALE_BUILD_SOLVER)
  add_subdirectory(solver)
endif()
add_subdirectory(render)
add_subdirectory(post)

if(TAMALE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(TAMALE_BUILD_BENCH AND TAMALE_BUILD_SOLVER)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
