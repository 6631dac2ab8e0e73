# Command-line parsing: CLI11 (Debian libcli11-dev, header-only; scripts/setup.sh).
find_package(CLI11 CONFIG REQUIRED)
add_executable(paper_reproduction paper_reproduction.cc)
target_link_libraries(paper_reproduction PRIVATE blockwork::diagrams CLI11::CLI11)
target_compile_options(paper_reproduction PRIVATE ${BLOCKWORK_WARNINGS})
# Where scripts/plot_*.gp live (overridable at run time with --scripts DIR).
target_compile_definitions(paper_reproduction PRIVATE BLOCKWORK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The README's example; ctest runs it (readme_example) so the README stays true.
add_executable(oscillator oscillator.cc)
target_link_libraries(oscillator PRIVATE blockwork::blocks)
target_compile_options(oscillator PRIVATE ${BLOCKWORK_WARNINGS})
if(BLOCKWORK_BUILD_TESTS)
  # The program checks its final state against the closed form and fails
  # through its exit code (a PASS_REGULAR_EXPRESSION would make CTest ignore it).
  add_test(NAME readme_example COMMAND oscillator)
endif()

# The main job's command line: invalid values refused (exit status 2, one
# line naming option and value), --out failures with the OS reason, and
# --opt=value equal to --opt value.
if(BLOCKWORK_BUILD_TESTS)
  add_test(NAME paper_reproduction_options
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:paper_reproduction>
                   -DWORK=${PROJECT_BINARY_DIR}/options_test -P ${CMAKE_CURRENT_SOURCE_DIR}/options_test.cmake)
endif()

# The main job's figures for a variant without the observer (needs gnuplot,
# which scripts/setup.sh installs; not registered without it, and said so).
if(BLOCKWORK_BUILD_TESTS)
  find_program(BLOCKWORK_GNUPLOT gnuplot)
  if(BLOCKWORK_GNUPLOT)
    add_test(NAME paper_figures_without_observer
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:paper_reproduction>
                     -DWORK=${PROJECT_BINARY_DIR}/figures_test -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
  else()
    message(STATUS "gnuplot not found: test paper_figures_without_observer not registered (scripts/setup.sh installs it)")
  endif()
  # Every file the program writes (figures, SVG views, --all-variants'
  # folders) lands inside --out, also for a folder name with a quote.
  find_program(BLOCKWORK_DOT dot)
  if(BLOCKWORK_GNUPLOT AND BLOCKWORK_DOT)
    add_test(NAME paper_reproduction_writes_inside_out
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:paper_reproduction>
                     -DWORK=${PROJECT_BINARY_DIR}/inside_out_test -P ${CMAKE_CURRENT_SOURCE_DIR}/inside_out_test.cmake)
  else()
    message(STATUS "gnuplot or dot not found: test paper_reproduction_writes_inside_out not registered")
  endif()
  # tests/hardening/run_directory_test.cc starts the program (signals, the
  # run directory): hardening_tests, made in tests/ after this folder, is
  # built with it, so ctest never runs a stale program.
  function(blockwork_hardening_needs_paper_reproduction)
    if(TARGET hardening_tests)
      add_dependencies(hardening_tests paper_reproduction)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL blockwork_hardening_needs_paper_reproduction)
endif()

# The examples of docs/examples.md. Each checks its numbers (against a closed
# form, or by GoogleTest assertions) and fails through its exit code.
add_executable(bouncing_ball bouncing_ball.cc)
target_link_libraries(bouncing_ball PRIVATE blockwork::framework)
target_compile_options(bouncing_ball PRIVATE ${BLOCKWORK_WARNINGS})
add_executable(sampled_data sampled_data.cc)
target_link_libraries(sampled_data PRIVATE blockwork::blocks)
target_compile_options(sampled_data PRIVATE ${BLOCKWORK_WARNINGS})
if(BLOCKWORK_BUILD_TESTS)
  add_test(NAME example_bouncing_ball COMMAND bouncing_ball)
  add_test(NAME example_sampled_data COMMAND sampled_data)
  # How a user unit-tests a block: a GoogleTest program, one ctest test per
  # TEST. (tests/ finds GoogleTest too, but is added after this folder.)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(block_unit_test block_unit_test.cc)
  target_link_libraries(block_unit_test PRIVATE blockwork::framework GTest::gmock GTest::gtest_main)
  target_compile_options(block_unit_test PRIVATE ${BLOCKWORK_WARNINGS})
  gtest_discover_tests(block_unit_test TEST_PREFIX example_block_unit_test. DISCOVERY_TIMEOUT 120)
endif()

# The paper loop's closed-loop eigenvalues (docs/results.md).
add_executable(paper_linearization paper_linearization.cc)
target_link_libraries(paper_linearization PRIVATE blockwork::diagrams)
target_compile_options(paper_linearization PRIVATE ${BLOCKWORK_WARNINGS})

# The paper loop's diagram files, generated from its C++ build; ctest checks
# that the shipped diagrams/paper/*.yaml are current.
add_executable(paper_files paper_files.cc)
target_link_libraries(paper_files PRIVATE blockwork::diagrams blockwork::io CLI11::CLI11)
target_compile_options(paper_files PRIVATE ${BLOCKWORK_WARNINGS})
if(BLOCKWORK_BUILD_TESTS)
  add_test(NAME paper_files_current COMMAND paper_files --check ${PROJECT_SOURCE_DIR}/diagrams/paper)
endif()
