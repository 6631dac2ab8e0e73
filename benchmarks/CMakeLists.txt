# Google Benchmark programs: one program per benchmarks/*_bench.cc
# (bench_<name>). Built by the normal build (warning-free), never run by CI;
# docs/performance.md lists the command that reproduces every figure.
find_package(benchmark 1.5 REQUIRED)

set(BLOCKWORK_BENCH_LIBS blockwork::framework blockwork::blocks blockwork::robot blockwork::io blockwork_test_models
    benchmark::benchmark)
if(TARGET blockwork_diagrams)
  list(APPEND BLOCKWORK_BENCH_LIBS blockwork::diagrams)
endif()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src IN LISTS bench_sources)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" stem ${stem})
  # The closed-loop and diagram-file benchmarks need the paper's diagram (diagrams/).
  if((stem STREQUAL "closed_loop" OR stem STREQUAL "diagram_file") AND NOT TARGET blockwork_diagrams)
    continue()
  endif()
  add_executable(bench_${stem} ${src})
  target_link_libraries(bench_${stem} PRIVATE ${BLOCKWORK_BENCH_LIBS})
  target_compile_options(bench_${stem} PRIVATE ${BLOCKWORK_WARNINGS})
  target_compile_definitions(bench_${stem} PRIVATE BLOCKWORK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Studies: RunStudy in process, and the built `blockwork sweep` (and, with
# the MPI runner, `mpirun -n N blockwork sweep`) as child processes.
if(TARGET bench_study)
  target_link_libraries(bench_study PRIVATE blockwork::studies)
  target_compile_definitions(bench_study PRIVATE BLOCKWORK_PROGRAM="$<TARGET_FILE:blockwork>")
  if(TARGET blockwork_studies_mpi AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(bench_study PRIVATE BLOCKWORK_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(bench_study blockwork)
endif()
