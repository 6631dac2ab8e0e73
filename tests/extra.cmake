# Builds a downstream project against the installed tree (find_package(blockwork)).
set(_bw_downstream_flags "")
if(BLOCKWORK_SANITIZE)
  set(_bw_downstream_flags "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined;-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
add_test(NAME downstream_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK=${PROJECT_BINARY_DIR}/downstream "-DEXTRA_FLAGS=${_bw_downstream_flags}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(downstream_install PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
