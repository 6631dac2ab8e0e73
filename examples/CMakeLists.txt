add_executable(paper_reproduction paper_reproduction.cc)
target_link_libraries(paper_reproduction PRIVATE blockwork::diagrams)
target_compile_options(paper_reproduction PRIVATE ${BLOCKWORK_WARNINGS})
# Where scripts/plot_*.gp live (overridable at run time with --scripts DIR).
target_compile_definitions(paper_reproduction PRIVATE BLOCKWORK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
