cmake_minimum_required(VERSION 3.16)
project(neuroloco VERSION 0.1.0 LANGUAGES CXX)

# Adaptive neural locomotion controller for a simulated quadruped, distributed over Fast DDS.
# One target per component; each process folder holds a logic library (no DDS) and a thin main.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Debian's Simbody is built without NDEBUG and its headers change with it: code compiled with -DNDEBUG
# against it crashes. So our optimised builds never define NDEBUG (see docs/ and the reference on Simbody).
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "Release flags (no NDEBUG: Simbody ABI)" FORCE)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g" CACHE STRING "RelWithDebInfo flags (no NDEBUG)" FORCE)

option(NEUROLOCO_WERROR "Treat warnings in our code as errors" OFF)
option(NEUROLOCO_BUILD_TESTS "Build the GoogleTest suite" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings apply to our targets only; third-party headers come in as SYSTEM includes through their
# imported targets, so they never warn.
add_library(neuroloco_warnings INTERFACE)
target_compile_options(neuroloco_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${NEUROLOCO_WERROR}>:-Werror>)

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(scenario)
add_subdirectory(leg_controller)
add_subdirectory(body_reflex)
add_subdirectory(simulator)
add_subdirectory(orchestrator)

if(NEUROLOCO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
