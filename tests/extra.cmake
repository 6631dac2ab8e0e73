# Builds a downstream project against the installed tree (find_package(blockwork)).
set(_bw_downstream_flags "")
if(BLOCKWORK_SANITIZE)
  set(_bw_downstream_flags "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined;-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
add_test(NAME downstream_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK=${PROJECT_BINARY_DIR}/downstream "-DEXTRA_FLAGS=${_bw_downstream_flags}"
          "-DSUNDIALS_USED=${SUNDIALS_DIR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(downstream_install PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# The API reference (Doxygen over the installed headers), which fails on an
# undocumented public member. Not run under the sanitizers (nothing to
# sanitize). scripts/test.sh requires Doxygen, so the test cannot vanish.
find_program(BLOCKWORK_DOXYGEN doxygen)
if(BLOCKWORK_DOXYGEN)
  add_test(NAME api_reference
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK=${PROJECT_BINARY_DIR}/apidoc -DDOXYGEN=${BLOCKWORK_DOXYGEN}
            -DBLOCKWORK_VERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/apidoc.cmake)
  set_tests_properties(api_reference PROPERTIES LABELS "apidoc;no_sanitizer" TIMEOUT 300)
elseif(BLOCKWORK_REQUIRE_DOXYGEN)
  message(FATAL_ERROR "BLOCKWORK_REQUIRE_DOXYGEN: doxygen not found (scripts/setup.sh installs it)")
else()
  message(STATUS "doxygen not found: test api_reference not registered (scripts/setup.sh installs it)")
endif()
