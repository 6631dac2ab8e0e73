# The diagram-file fuzz target (diagram_file_fuzz.cc).
#  - In the fuzz build (-DBLOCKWORK_FUZZ=ON, clang): linked with libFuzzer;
#    scripts/fuzz.sh runs it for a bounded time from corpus/ (and
#    diagrams/paper/) with yaml.dict, in a fresh folder holding copies of
#    files/ and of the paper files (what includes and bases can name).
#  - In the normal builds: linked with replay_main.cc and run on corpus/ as
#    the test diagram_file_fuzz_corpus (in files/), so every seed and every
#    input a fuzz run found stays checked by the Release and sanitized suites.
if(BLOCKWORK_FUZZ)
  add_executable(diagram_file_fuzz diagram_file_fuzz.cc)
  target_link_libraries(diagram_file_fuzz PRIVATE blockwork::io)
  target_compile_options(diagram_file_fuzz PRIVATE ${BLOCKWORK_WARNINGS})
  target_link_options(diagram_file_fuzz PRIVATE -fsanitize=fuzzer)
else()
  add_executable(diagram_file_fuzz_replay diagram_file_fuzz.cc replay_main.cc)
  target_link_libraries(diagram_file_fuzz_replay PRIVATE blockwork::io)
  target_compile_options(diagram_file_fuzz_replay PRIVATE ${BLOCKWORK_WARNINGS})
  add_test(NAME diagram_file_fuzz_corpus COMMAND diagram_file_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/files)
  set_tests_properties(diagram_file_fuzz_corpus PROPERTIES TIMEOUT 300)
  # The paper's files, which seed the fuzz runs too (their variants name
  # base: nominal.yaml, so they are replayed in their own folder).
  if(EXISTS ${PROJECT_SOURCE_DIR}/diagrams/paper)
    add_test(NAME diagram_file_fuzz_paper_files COMMAND diagram_file_fuzz_replay ${PROJECT_SOURCE_DIR}/diagrams/paper
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/diagrams/paper)
    set_tests_properties(diagram_file_fuzz_paper_files PROPERTIES TIMEOUT 300)
  endif()
endif()
