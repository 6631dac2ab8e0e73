cmake_minimum_required(VERSION 3.20)
project(blockwork VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLOCKWORK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BLOCKWORK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(BLOCKWORK_BUILD_EXAMPLES "Build the examples" ON)
option(BLOCKWORK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BLOCKWORK_SANITIZE_THREAD "Build with ThreadSanitizer (scripts/test.sh builds the framework tests so)" OFF)
# The diagram-file fuzz build (clang only, its own build folder): the
# libraries the loader needs (framework, blocks, robot, io) instrumented for
# libFuzzer under ASan + UBSan, and the fuzz target tests/fuzz/; no tests,
# examples, benchmarks or diagrams (docs/hardening.md, "Fuzzing").
option(BLOCKWORK_FUZZ "Build only the diagram-file loader and its libFuzzer target (clang)" OFF)
# Debian 12's SUNDIALS has KLU. Without it the KLU tests accept the "built
# without KLU" error, so scripts/test.sh requires it: a broken detection
# fails the configure step instead of passing those tests vacuously.
option(BLOCKWORK_REQUIRE_KLU "Fail the configure step if SUNDIALS has no KLU linear solver" OFF)
# scripts/test.sh requires Doxygen too: without it the API-reference test
# would not be registered at all.
option(BLOCKWORK_REQUIRE_DOXYGEN "Fail the configure step if doxygen is not found (tests)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# SUNDIALS: the optimized build scripts/sundials.sh makes from Debian's
# source package (the set-up runs it), unless told to use Debian's binary
# package, which is compiled without optimization (docs/simulator.md,
# "SUNDIALS"): the same steps and results, about 1.6 times the time.
option(BLOCKWORK_USE_DEBIAN_SUNDIALS "Use Debian's libsundials-dev (compiled without optimization)" OFF)
option(BLOCKWORK_REQUIRE_OPTIMIZED_SUNDIALS "Fail the configure step unless the optimized SUNDIALS is used" OFF)
set(BLOCKWORK_SUNDIALS_OPTIMIZED OFF)
# A build folder configured before the optimized build existed has
# Debian's package cached in SUNDIALS_DIR: that is not a choice (the option
# is), so it is looked up again.
if(NOT BLOCKWORK_USE_DEBIAN_SUNDIALS AND SUNDIALS_DIR MATCHES "^/usr/lib/([^/]+/)?cmake/sundials/?$")
  unset(SUNDIALS_DIR CACHE)
elseif(BLOCKWORK_USE_DEBIAN_SUNDIALS AND SUNDIALS_DIR MATCHES "/sundials-[^/]*-O2/install/")
  unset(SUNDIALS_DIR CACHE)  # and the other way
endif()
if(NOT BLOCKWORK_USE_DEBIAN_SUNDIALS AND NOT SUNDIALS_DIR)
  execute_process(COMMAND dpkg-query -W "-f=\${Version}" libsundials-dev OUTPUT_VARIABLE _bw_sundials_version
                  RESULT_VARIABLE _bw_dpkg ERROR_QUIET)
  if(DEFINED ENV{BLOCKWORK_CACHE})
    set(_bw_cache $ENV{BLOCKWORK_CACHE})
  else()
    set(_bw_cache $ENV{HOME}/.cache/blockwork)
  endif()
  set(_bw_optimized ${_bw_cache}/sundials-${_bw_sundials_version}-O2/install)
  if(_bw_dpkg EQUAL 0 AND EXISTS ${_bw_optimized}/.blockwork-complete)
    set(SUNDIALS_DIR ${_bw_optimized}/lib/cmake/sundials CACHE PATH "SUNDIALS's CMake package" FORCE)
  endif()
endif()
find_package(SUNDIALS REQUIRED)
if(SUNDIALS_DIR MATCHES "/sundials-[^/]*-O2/install/")
  set(BLOCKWORK_SUNDIALS_OPTIMIZED ON)
  message(STATUS "SUNDIALS: the optimized build in ${SUNDIALS_DIR}")
elseif(BLOCKWORK_REQUIRE_OPTIMIZED_SUNDIALS)
  message(FATAL_ERROR "BLOCKWORK_REQUIRE_OPTIMIZED_SUNDIALS: found SUNDIALS in '${SUNDIALS_DIR}', not the optimized build "
                      "of scripts/sundials.sh (run it, or scripts/setup.sh)")
elseif(NOT BLOCKWORK_USE_DEBIAN_SUNDIALS)
  message(WARNING "SUNDIALS: using Debian's libsundials-dev, compiled without optimization: simulations take about "
                  "1.6 times as long (the same steps and results). scripts/sundials.sh builds the optimized one.")
endif()
find_package(Boost 1.71 REQUIRED)  # Boost.Graph is header-only
find_package(yaml-cpp REQUIRED)    # io/ only (diagram files)

set(BLOCKWORK_WARNINGS -Wall -Wextra -Wpedantic)
if(BLOCKWORK_SANITIZE AND BLOCKWORK_SANITIZE_THREAD)
  message(FATAL_ERROR "BLOCKWORK_SANITIZE and BLOCKWORK_SANITIZE_THREAD exclude each other: use two build folders")
endif()
if(BLOCKWORK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BLOCKWORK_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(BLOCKWORK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BLOCKWORK_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(BLOCKWORK_SANITIZE OR BLOCKWORK_SANITIZE_THREAD)
    message(FATAL_ERROR "BLOCKWORK_FUZZ brings its own sanitizers: leave BLOCKWORK_SANITIZE* off")
  endif()
  # Coverage instrumentation everywhere; only the fuzz target links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

# Headers are included as <blockwork/framework/...>, <blockwork/blocks/...>,
# <blockwork/diagrams/...>, in the source tree as for an installed package.
# The build tree gets an include/blockwork/ folder whose entries link to the
# library folders, so only the library headers resolve under that prefix
# (never tests/ or benchmarks/), and the source root itself is on no
# include path: `#include <framework/system.h>` does not compile anywhere.
set(BLOCKWORK_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${BLOCKWORK_BUILD_INCLUDE_DIR}/blockwork)
foreach(dir framework blocks diagrams io studies)
  if(NOT EXISTS ${BLOCKWORK_BUILD_INCLUDE_DIR}/blockwork/${dir})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir} ${BLOCKWORK_BUILD_INCLUDE_DIR}/blockwork/${dir} SYMBOLIC)
  endif()
endforeach()

# ---- libraries -------------------------------------------------------------
file(GLOB BLOCKWORK_FRAMEWORK_SOURCES CONFIGURE_DEPENDS framework/*.cc framework/internal/*.cc framework/sundials/*.cc
     framework/analysis/*.cc)
add_library(blockwork_framework ${BLOCKWORK_FRAMEWORK_SOURCES})
add_library(blockwork::framework ALIAS blockwork_framework)
# Bit-identical to SUNDIALS' own vector operations: no a * x + y fused into an FMA.
set_source_files_properties(framework/sundials/compiled_vector_ops.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                            SKIP_PRECOMPILE_HEADERS ON)
set_target_properties(blockwork_framework PROPERTIES EXPORT_NAME framework OUTPUT_NAME blockwork_framework)
target_include_directories(blockwork_framework PUBLIC
  $<BUILD_INTERFACE:${BLOCKWORK_BUILD_INCLUDE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(blockwork_framework
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
          SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolband SUNDIALS::sunmatrixdense
          SUNDIALS::sunmatrixband SUNDIALS::sunnonlinsolfixedpoint Boost::boost)
if(TARGET SUNDIALS::sunlinsolklu)
  target_link_libraries(blockwork_framework PRIVATE SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse)
  target_compile_definitions(blockwork_framework PRIVATE BLOCKWORK_HAVE_KLU=1)
elseif(BLOCKWORK_REQUIRE_KLU)
  message(FATAL_ERROR "BLOCKWORK_REQUIRE_KLU: SUNDIALS was found without the KLU linear solver (SUNDIALS::sunlinsolklu)")
endif()
target_compile_options(blockwork_framework PRIVATE ${BLOCKWORK_WARNINGS})
target_precompile_headers(blockwork_framework PRIVATE <Eigen/Dense> <blockwork/framework/context.h>
                          <blockwork/framework/system.h>)

# The primitives in blocks/, the block library in its group folders.
set(BLOCKWORK_LIBRARY_GROUPS linear control discrete nonlinear sources lookup)
set(_bw_block_globs blocks/*.cc)
foreach(group IN LISTS BLOCKWORK_LIBRARY_GROUPS)
  list(APPEND _bw_block_globs blocks/${group}/*.cc)
endforeach()
file(GLOB BLOCKWORK_BLOCKS_SOURCES CONFIGURE_DEPENDS ${_bw_block_globs})
add_library(blockwork_blocks ${BLOCKWORK_BLOCKS_SOURCES})
add_library(blockwork::blocks ALIAS blockwork_blocks)
set_target_properties(blockwork_blocks PROPERTIES EXPORT_NAME blocks OUTPUT_NAME blockwork_blocks)
target_link_libraries(blockwork_blocks PUBLIC blockwork_framework)
target_compile_options(blockwork_blocks PRIVATE ${BLOCKWORK_WARNINGS})
# Every block includes Eigen and the LeafSystem declarations: precompiled once.
target_precompile_headers(blockwork_blocks PRIVATE <Eigen/Dense> <blockwork/framework/leaf_system.h>
                          <blockwork/blocks/block_checks.h>)

file(GLOB BLOCKWORK_ROBOT_SOURCES CONFIGURE_DEPENDS blocks/robot/*.cc)
add_library(blockwork_robot ${BLOCKWORK_ROBOT_SOURCES})
add_library(blockwork::robot ALIAS blockwork_robot)
set_target_properties(blockwork_robot PROPERTIES EXPORT_NAME robot OUTPUT_NAME blockwork_robot)
target_link_libraries(blockwork_robot PUBLIC blockwork_blocks)
target_compile_options(blockwork_robot PRIVATE ${BLOCKWORK_WARNINGS})
target_precompile_headers(blockwork_robot REUSE_FROM blockwork_blocks)

file(GLOB BLOCKWORK_DIAGRAMS_SOURCES CONFIGURE_DEPENDS diagrams/*.cc)
if(BLOCKWORK_DIAGRAMS_SOURCES AND NOT BLOCKWORK_FUZZ)
  add_library(blockwork_diagrams ${BLOCKWORK_DIAGRAMS_SOURCES})
  add_library(blockwork::diagrams ALIAS blockwork_diagrams)
  set_target_properties(blockwork_diagrams PROPERTIES EXPORT_NAME diagrams OUTPUT_NAME blockwork_diagrams)
  target_link_libraries(blockwork_diagrams PUBLIC blockwork_robot)
  target_compile_options(blockwork_diagrams PRIVATE ${BLOCKWORK_WARNINGS})
  target_precompile_headers(blockwork_diagrams REUSE_FROM blockwork_blocks)
endif()

# Diagram files (YAML): load, save, paths. The only library that sees yaml-cpp.
file(GLOB BLOCKWORK_IO_SOURCES CONFIGURE_DEPENDS io/*.cc)
add_library(blockwork_io ${BLOCKWORK_IO_SOURCES})
add_library(blockwork::io ALIAS blockwork_io)
set_target_properties(blockwork_io PROPERTIES EXPORT_NAME io OUTPUT_NAME blockwork_io)
find_package(Threads REQUIRED)    # io/deep_stack.cc: the loader's own deep-stack thread
target_link_libraries(blockwork_io PUBLIC blockwork_robot Threads::Threads PRIVATE yaml-cpp)
target_compile_options(blockwork_io PRIVATE ${BLOCKWORK_WARNINGS})
target_precompile_headers(blockwork_io REUSE_FROM blockwork_blocks)

# studies/: case generation, the thread runner, the journal; studies/mpi/
# the MPI runner, the only code that sees MPI.
file(GLOB BLOCKWORK_STUDIES_SOURCES CONFIGURE_DEPENDS studies/*.cc)
add_library(blockwork_studies ${BLOCKWORK_STUDIES_SOURCES})
add_library(blockwork::studies ALIAS blockwork_studies)
set_target_properties(blockwork_studies PROPERTIES EXPORT_NAME studies OUTPUT_NAME blockwork_studies)
target_link_libraries(blockwork_studies PUBLIC blockwork_io Threads::Threads)
target_compile_options(blockwork_studies PRIVATE ${BLOCKWORK_WARNINGS})
target_compile_definitions(blockwork_studies PRIVATE BLOCKWORK_VERSION="${PROJECT_VERSION}")
target_precompile_headers(blockwork_studies REUSE_FROM blockwork_blocks)

find_package(MPI REQUIRED COMPONENTS CXX)
file(GLOB BLOCKWORK_STUDIES_MPI_SOURCES CONFIGURE_DEPENDS studies/mpi/*.cc)
if(BLOCKWORK_STUDIES_MPI_SOURCES)
  add_library(blockwork_studies_mpi ${BLOCKWORK_STUDIES_MPI_SOURCES})
  add_library(blockwork::studies_mpi ALIAS blockwork_studies_mpi)
  set_target_properties(blockwork_studies_mpi PROPERTIES EXPORT_NAME studies_mpi OUTPUT_NAME blockwork_studies_mpi)
  target_link_libraries(blockwork_studies_mpi PUBLIC blockwork_studies PRIVATE MPI::MPI_CXX)
  target_compile_options(blockwork_studies_mpi PRIVATE ${BLOCKWORK_WARNINGS})
endif()

# The blockwork command (tools/; docs/diagram-files.md): the only place that
# sees CLI11 (Debian libcli11-dev, header-only). Installed with the libraries.
find_package(CLI11 CONFIG REQUIRED)
file(GLOB BLOCKWORK_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cc)
add_executable(blockwork ${BLOCKWORK_TOOL_SOURCES})
target_link_libraries(blockwork PRIVATE blockwork::io blockwork::studies CLI11::CLI11)
if(TARGET blockwork_studies_mpi)
  target_link_libraries(blockwork PRIVATE blockwork::studies_mpi)
  target_compile_definitions(blockwork PRIVATE BLOCKWORK_HAVE_MPI=1)
endif()
target_compile_options(blockwork PRIVATE ${BLOCKWORK_WARNINGS})
target_compile_definitions(blockwork PRIVATE BLOCKWORK_VERSION="${PROJECT_VERSION}")
install(TARGETS blockwork RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- install + package config ----------------------------------------------
include(cmake/Install.cmake OPTIONAL)

# ---- examples, tests, benchmarks --------------------------------------------
if(BLOCKWORK_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
# enable_testing() first: examples/ registers tests too (the README's example,
# the main job's figures), and add_test before it is silently ignored.
if(BLOCKWORK_BUILD_TESTS)
  enable_testing()
endif()
if(BLOCKWORK_BUILD_EXAMPLES AND EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(BLOCKWORK_BUILD_TESTS OR BLOCKWORK_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(BLOCKWORK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(BLOCKWORK_BUILD_BENCHMARKS AND EXISTS ${PROJECT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
