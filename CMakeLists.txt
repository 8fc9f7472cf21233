cmake_minimum_required(VERSION 3.22)
project(tubempc VERSION 0.1.0 DESCRIPTION "Robust tube MPC by constraint restriction" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TUBEMPC_BUILD_TESTS "Build the verification suite" ON)
option(TUBEMPC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TUBEMPC_BUILD_CLI "Build the tubempc command-line program" ON)
option(TUBEMPC_BUILD_PYTHON "Build the tubempc Python module (pybind11; skipped without the Python headers)" ON)
option(TUBEMPC_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# -march=native for every target (off by default, so that an installed library runs on any
# x86-64): what reports/bench/run.sh measures, as DAQP's NATIVE_OPTIMIZATION does. The benchmark
# JSON (context "tubempc_build") and reports/bench/machine.txt say which build was measured.
option(TUBEMPC_NATIVE "Compile with -march=native (not portable; for benchmarks)" OFF)
if(TUBEMPC_NATIVE)
  add_compile_options(-march=native)
  set(TUBEMPC_BUILD_DESCRIPTION "${CMAKE_BUILD_TYPE}, -march=native")
else()
  set(TUBEMPC_BUILD_DESCRIPTION "${CMAKE_BUILD_TYPE}, portable (no -march)")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# CGAL (with GMP rationals) is used only by the tubempc::exact target.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(tubempc_warnings INTERFACE)
target_compile_options(tubempc_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(lib)

if(TUBEMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(verification)
endif()
if(TUBEMPC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
