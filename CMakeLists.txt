cmake_minimum_required(VERSION 3.20)
project(thicket VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(THICKET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(THICKET_BUILD_BENCH "Build the Google Benchmark cases" ON)
option(THICKET_NATIVE "Compile with -march=native" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(THICKET_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CHOLMOD REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE THICKET_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT THICKET_GIT_REVISION)
  set(THICKET_GIT_REVISION "unknown")
endif()

add_subdirectory(kernels)
add_subdirectory(engine)

if(THICKET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(THICKET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
