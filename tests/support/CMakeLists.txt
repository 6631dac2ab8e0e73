# Test support shared by the test programs and the benchmarks: models with a
# known answer (Van der Pol from primitives and as one leaf, the paper's loop
# as one flat function) and the allocation counter. Included as
# "support/<file>.h".
add_library(blockwork_test_models INTERFACE)
target_include_directories(blockwork_test_models INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(blockwork_test_models INTERFACE blockwork::blocks blockwork::robot)
if(TARGET blockwork_diagrams)
  target_link_libraries(blockwork_test_models INTERFACE blockwork::diagrams)
endif()
