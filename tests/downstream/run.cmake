# ctest driver: install the build tree into a fresh prefix, then configure,
# build and run tests/downstream against it.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix RESULT_VARIABLE r OUTPUT_QUIET)
if(r)
  message(FATAL_ERROR "cmake --install failed (${r})")
endif()
# The installed package names no path of the build tree, nor the cache the
# optimized SUNDIALS was built in (it is installed with the package).
file(GLOB_RECURSE _installed_cmake ${WORK}/prefix/*.cmake)
foreach(f IN LISTS _installed_cmake)
  file(READ ${f} text)
  set(outside_paths "${BUILD_DIR}")
  if(SUNDIALS_USED MATCHES "-O2/install/")  # the optimized SUNDIALS's cache
    string(REGEX REPLACE "/lib/cmake/sundials/?$" "" cache "${SUNDIALS_USED}")
    list(APPEND outside_paths "${cache}")
  endif()
  foreach(outside IN LISTS outside_paths)
    string(FIND "${text}" "${outside}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "the installed ${f} names '${outside}': the package must stand alone")
    endif()
  endforeach()
endforeach()
# The blockwork command is installed with the libraries and runs from the prefix.
execute_process(COMMAND ${WORK}/prefix/bin/blockwork version RESULT_VARIABLE r OUTPUT_VARIABLE out)
if(r OR NOT out MATCHES "^blockwork [0-9]+\\.[0-9]+\\.[0-9]+\n$")
  message(FATAL_ERROR "the installed blockwork command failed (${r}): ${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/downstream -B ${WORK}/build
                        -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release ${EXTRA_FLAGS}
                RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "configuring the downstream project failed (${r})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "building the downstream project failed (${r})")
endif()
execute_process(COMMAND ${WORK}/build/downstream RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "the downstream program failed (${r})")
endif()
