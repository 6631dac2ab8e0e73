find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

# One test program per folder of tests/ (tests/<area>/*.cc -> <area>_tests),
# linked against every blockwork library, so adding a test file or an area
# needs no CMake edit.
set(BLOCKWORK_TEST_LIBS blockwork::framework blockwork::blocks blockwork::robot blockwork::io blockwork_test_models)
if(TARGET blockwork_diagrams)
  list(APPEND BLOCKWORK_TEST_LIBS blockwork::diagrams)
endif()
if(TARGET blockwork_studies)
  list(APPEND BLOCKWORK_TEST_LIBS blockwork::studies)
endif()

file(GLOB areas RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT areas)
# framework first: its program makes the precompiled header the others reuse.
list(REMOVE_ITEM areas framework)
list(PREPEND areas framework)
foreach(area IN LISTS areas)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area} OR area STREQUAL "data" OR area STREQUAL "support" OR area STREQUAL "downstream"
     OR area STREQUAL "fuzz")
    continue()
  endif()
  # paper_files runs only in the Release build (label no_sanitizer, below):
  # the sanitized builds do not compile it either.
  if(area STREQUAL "paper_files" AND (BLOCKWORK_SANITIZE OR BLOCKWORK_SANITIZE_THREAD))
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cc)
  if(NOT sources)
    continue()
  endif()
  set(name ${area}_tests)
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cc)
  # Framework-level tests depend on the framework alone, the block
  # library's (tests/blocks_<group>/) on the blocks.
  if(area MATCHES "^blocks_")
    target_link_libraries(${name} PRIVATE blockwork::framework blockwork::blocks GTest::gmock GTest::gtest
                                          GTest::gtest_main Threads::Threads)
  elseif(area MATCHES "^studies")
    # The studies' tests need no paper loop or test models: the
    # ThreadSanitizer build compiles what they link, and no more.
    target_link_libraries(${name} PRIVATE blockwork::studies GTest::gmock GTest::gtest GTest::gtest_main Threads::Threads)
  elseif(area STREQUAL "framework" OR area STREQUAL "simulator" OR area STREQUAL "randomized" OR area STREQUAL "graphviz")
    target_link_libraries(${name} PRIVATE blockwork::framework GTest::gmock GTest::gtest GTest::gtest_main
                                          Threads::Threads)
  else()
    target_link_libraries(${name} PRIVATE ${BLOCKWORK_TEST_LIBS} GTest::gmock GTest::gtest GTest::gtest_main
                                          Threads::Threads)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${BLOCKWORK_WARNINGS})
  target_compile_definitions(${name} PRIVATE BLOCKWORK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             BLOCKWORK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # One precompiled header for every test program (GoogleTest, Eigen and the
  # framework headers nearly every test includes), made by framework_tests,
  # which every build of the suite compiles (the ThreadSanitizer one too):
  # it cuts a test file's compile time by about a third, paid in each build.
  if(name STREQUAL "framework_tests")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense>
                              <blockwork/framework/diagram_builder.h> <blockwork/framework/leaf_system.h>
                              <blockwork/framework/simulator.h>)
  else()
    target_precompile_headers(${name} REUSE_FROM framework_tests)
  endif()
  # paper_files: ten 10 s paper runs, twice each, whose point is bit equality
  # with the C++ build (67 s under ASan+UBSan); the loader they read is
  # sanitized by io_tests and the fuzz run, the paper runs by diagrams_tests.
  if(area STREQUAL "paper_files")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 LABELS no_sanitizer)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
  endif()
endforeach()

# tests/tools/ runs the built blockwork command, built with it.
if(TARGET tools_tests)
  target_compile_definitions(tools_tests PRIVATE BLOCKWORK_PROGRAM="$<TARGET_FILE:blockwork>")
  target_link_libraries(tools_tests PRIVATE util)  # forkpty: a terminal for the progress bar
  add_dependencies(tools_tests blockwork)
endif()

# tests/studies_mpi/ runs the built blockwork command under OpenMPI's
# launcher (FindMPI's MPIEXEC_EXECUTABLE), with the LeakSanitizer
# suppressions for OpenMPI's own leaks at exit; it unit-tests the runner's
# pieces too.
if(TARGET studies_mpi_tests)
  target_compile_definitions(studies_mpi_tests PRIVATE BLOCKWORK_PROGRAM="$<TARGET_FILE:blockwork>"
                             BLOCKWORK_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                             BLOCKWORK_MPI_SUPPRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/studies_mpi/openmpi.supp")
  target_link_libraries(studies_mpi_tests PRIVATE blockwork_studies_mpi)
  add_dependencies(studies_mpi_tests blockwork)
endif()

# The diagram-file fuzz target's corpus, replayed as a test (tests/fuzz/).
add_subdirectory(fuzz)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)
endif()
