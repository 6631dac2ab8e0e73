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
endif()
