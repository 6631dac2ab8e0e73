# ctest driver of the API reference: install the build tree into a fresh
# prefix, run Doxygen over the installed headers (docs/Doxyfile.in) and fail
# on every warning, each listed (an undocumented public member names its
# file and line). The HTML reference is left in ${WORK}/html.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix
                RESULT_VARIABLE r OUTPUT_QUIET)
if(r)
  message(FATAL_ERROR "cmake --install failed (${r})")
endif()
set(APIDOC_INCLUDE ${WORK}/prefix/include)
set(APIDOC_OUT ${WORK})
configure_file(${SOURCE_DIR}/docs/Doxyfile.in ${WORK}/Doxyfile @ONLY)
execute_process(COMMAND ${DOXYGEN} ${WORK}/Doxyfile RESULT_VARIABLE r ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "doxygen failed (${r}):\n${err}")
endif()
file(READ ${WORK}/warnings.log warnings)
string(REPLACE "${APIDOC_INCLUDE}/" "" warnings "${warnings}")
string(STRIP "${warnings}" warnings)
if(NOT warnings STREQUAL "")
  string(REGEX MATCHALL "\n" lines "\n${warnings}")
  list(LENGTH lines n)
  message(FATAL_ERROR "the API reference has ${n} warning(s); document every public member of the installed "
                      "headers (blockwork::internal is exempt):\n${warnings}")
endif()
file(GLOB pages ${WORK}/html/*.html)
list(LENGTH pages n)
if(n LESS 20)
  message(FATAL_ERROR "the API reference has only ${n} HTML pages")
endif()
message(STATUS "API reference: ${n} pages in ${WORK}/html, no warnings")
