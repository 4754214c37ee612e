cmake_minimum_required(VERSION 3.25)
project(cbfnav VERSION 0.1.0 LANGUAGES CXX)

# A CBF-adaptive architecture for visual UAV navigation between two ground robots
# (Sankaranarayanan et al., ICRA 2024). Modules, in dependency order:
#   frames (the shared types; Eigen) <- every module;
#   config (the one config reader; yaml-cpp) <- core, estimation, sim, apps;
#   solvers (Eigen, Ipopt, NLopt) <- core (barriers, filters, controllers, mission)
#   <- estimation (OpenCV ArUco, Ceres) and sim (plant, wind, sensors, camera) <- apps;
#   mavlink (the MAVLink v2 codec, links and PX4's conventions; Eigen only) <- apps

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CBFNAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CBFNAV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CBFNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CBFNAV_FUZZ "Build the fuzz targets of tests/fuzz with libFuzzer (clang only)" OFF)
option(CBFNAV_TSAN "Build with ThreadSanitizer (scripts/tsan.sh: the campaign and filter tests)" OFF)
if(CBFNAV_TSAN AND CBFNAV_SANITIZE)
  message(FATAL_ERROR "CBFNAV_TSAN and CBFNAV_SANITIZE exclude each other: build them apart")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(CBFNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CBFNAV_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# LLVM's lld links the ~80 executables (each with OpenCV, Ceres and Ipopt) 3-4x faster than BFD
# ld, out of CI's 25 minutes; the code it links is the same.
option(CBFNAV_USE_LLD "Link with lld when the compiler can" ON)
if(CBFNAV_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld CBFNAV_HAS_LLD)
  if(CBFNAV_HAS_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
if(CBFNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CBFNAV_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++")
  endif()
endif()  # tests/fuzz/CMakeLists.txt instruments the readers it fuzzes

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CbfnavDependencies)
include(CbfnavHelpers)
cbfnav_add_library_pch()

add_subdirectory(frames)
add_subdirectory(config)
add_subdirectory(solvers)
add_subdirectory(core)
add_subdirectory(estimation)
add_subdirectory(sim)
add_subdirectory(mavlink)
if(CBFNAV_SANITIZE)
  # The sanitizer build (scripts/sanitize.sh) tests the libraries; the apps are built only where a
  # fuzz target needs one of their pieces. The Release suite tests the apps.
  add_subdirectory(apps EXCLUDE_FROM_ALL)
else()
  add_subdirectory(apps)
endif()
include(CbfnavInstall)
# Module boundaries (issue 11): marker estimation links no QP solver. tests/CMakeLists.txt checks
# the link line itself too.
set(CBFNAV_SOLVER_LIBS "cbfnav_solvers|cbfnav::solvers|ipopt|nlopt|mumps")
cbfnav_check_link_closure(cbfnav_estimate FORBIDDEN "${CBFNAV_SOLVER_LIBS}")

if(CBFNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CBFNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
