add_executable(paper_reproduction paper_reproduction.cc)
target_link_libraries(paper_reproduction PRIVATE blockwork::diagrams)
target_compile_options(paper_reproduction PRIVATE ${BLOCKWORK_WARNINGS})
# Where scripts/plot_*.gp live (overridable at run time with --scripts DIR).
target_compile_definitions(paper_reproduction PRIVATE BLOCKWORK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The README's example; ctest runs it (readme_example) so the README stays true.
add_executable(oscillator oscillator.cc)
target_link_libraries(oscillator PRIVATE blockwork::blocks)
target_compile_options(oscillator PRIVATE ${BLOCKWORK_WARNINGS})
if(BLOCKWORK_BUILD_TESTS)
  add_test(NAME readme_example COMMAND oscillator)
  # x'' = -(4 + 0.5) x, x(0) = 1: x(10) = cos(10 sqrt(4.5)) = -0.712357,
  # v(10) = -sqrt(4.5) sin(10 sqrt(4.5)) = -1.488779; the default rtol 1e-6
  # gives -0.712348 -1.48873. Accepted: x in [-0.71238, -0.71233], v in
  # [-1.48899, -1.48860].
  set_tests_properties(readme_example PROPERTIES
                       PASS_REGULAR_EXPRESSION "^-0\\.7123[3-7][0-9]* +-1\\.488[6-9][0-9]*")
endif()

# The main job's figures for a variant without the observer (needs gnuplot,
# which scripts/setup.sh installs; skipped without it).
if(BLOCKWORK_BUILD_TESTS)
  find_program(BLOCKWORK_GNUPLOT gnuplot)
  if(BLOCKWORK_GNUPLOT)
    add_test(NAME paper_figures_without_observer
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:paper_reproduction>
                     -DWORK=${PROJECT_BINARY_DIR}/figures_test -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
  endif()
endif()
