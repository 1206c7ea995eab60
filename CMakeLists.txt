cmake_minimum_required(VERSION 3.18)
project(ecpd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module (python/) links every library into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# --- Optimised, but never -DNDEBUG ------------------------------------------------------
# Debian's Simbody 3.7 was built without NDEBUG and its headers change class layout under it
# (SimTKcommon/internal/StateImpl.h): a translation unit that includes Simbody and defines
# NDEBUG segfaults in realizeTopology(). CMake's Release/RelWithDebInfo/MinSizeRel add -DNDEBUG,
# so strip it from every configuration. model/simbody_guard.h turns a regression into a compile
# error, and tests/test_simbody_build.cpp into a failing test.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()
string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
# The closed loop's right-hand side at -O3 in Release builds: the position kinematics, the
# articulated-body pass and the law, whose fixed-size Eigen products (6×6 · 6, 3×3 · 3×3) GCC
# inlines at -O3 and not at -O2. Measured (callgrind, `ecpd simulate
# scenarios/sim-elbow-pd-15N.yaml`): 0.81× the instructions, the trace byte-identical (no
# fast-math: IEEE results do not depend on the optimisation level; x86-64 has no FMA to fuse).
function(ecpd_hot_path)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                              PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")
endfunction()

add_compile_options(-Wall -Wextra)
# libFuzzer programs for the parsers (tests/fuzz; README, "Fuzzing"): a clang build with
# coverage instrumentation and AddressSanitizer everywhere.
option(ECPD_FUZZ "Build the libFuzzer programs (configure with CMAKE_CXX_COMPILER=clang++)" OFF)
if(ECPD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()
# Sanitizer builds (scripts/sanitize.sh runs `ctest -L unit` under each): -DECPD_SANITIZE=
# address,undefined or =thread instruments our code; Simbody, Ipopt and SUNDIALS are Debian's,
# uninstrumented (tests/sanitizer-suppressions/ says what is suppressed in them, and why).
set(ECPD_SANITIZE "" CACHE STRING "Sanitizers for -fsanitize= (address,undefined | thread); empty for none")
if(ECPD_SANITIZE)
  if(NOT ECPD_SANITIZE MATCHES "^(address,undefined|undefined,address|address|undefined|thread)$")
    message(FATAL_ERROR "ECPD_SANITIZE='${ECPD_SANITIZE}': expected address,undefined or thread")
  endif()
  if(ECPD_FUZZ)
    message(FATAL_ERROR "ECPD_SANITIZE and ECPD_FUZZ both choose sanitizers; give one")
  endif()
  # -fno-sanitize-recover: a finding fails the test instead of scrolling past.
  add_compile_options(-fsanitize=${ECPD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ECPD_SANITIZE})
endif()
option(ECPD_WERROR "Treat warnings as errors" ON)
if(ECPD_WERROR)
  add_compile_options(-Werror)
endif()

# --- Dependencies: Debian 12 packages (scripts/install-deps.sh) ---------------------------
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(fmt REQUIRED)
# A library-only build: -DECPD_BUILD_TESTS=OFF -DECPD_BUILD_BENCHMARKS=OFF needs neither
# GoogleTest nor Google Benchmark.
option(ECPD_BUILD_TESTS "Build the test suite (ctest)" ON)
option(ECPD_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
if(ECPD_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(ECPD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Version and git revision, for provenance in every output.
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE ECPD_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0 OR ECPD_GIT_REVISION STREQUAL "")
  set(ECPD_GIT_REVISION "unknown")
endif()
# Where the bundled data lives (the program also looks beside itself; see model/paths.cpp).
set(ECPD_SOURCE_DIR "${CMAKE_SOURCE_DIR}")
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/ecpd/version.h @ONLY)

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(integrators)
add_subdirectory(controller)
add_subdirectory(simulation)
add_subdirectory(verification)
add_subdirectory(tuning)
add_subdirectory(reports)
add_subdirectory(falsification)
add_subdirectory(apps)

if(ECPD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ECPD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The Python module (pybind11, for /usr/bin/python3) and its tests; the CMake package.
option(ECPD_PYTHON "Build the Python module ecpd (python/)" ON)
if(ECPD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/ecpdPackage.cmake)
