# A tiny project that uses an installed blockwork, as a user's would.
cmake_minimum_required(VERSION 3.20)
project(blockwork_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(blockwork REQUIRED)
add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE blockwork::framework)

# The package's include path holds <prefix>/include only: the old form
# <framework/system.h> must not resolve. (main.cc, which includes
# <blockwork/framework/...>, is the positive control.)
try_compile(BLOCKWORK_OLD_INCLUDE_FORM_COMPILES ${CMAKE_BINARY_DIR}/old_include_form
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/old_include_form.cc
  LINK_LIBRARIES blockwork::framework
  CXX_STANDARD 17
  OUTPUT_VARIABLE _old_form_output)
if(BLOCKWORK_OLD_INCLUDE_FORM_COMPILES)
  message(FATAL_ERROR "#include <framework/system.h> resolves against the installed package; "
                      "its include path must be <prefix>/include only")
endif()
if(NOT _old_form_output MATCHES "framework/system.h")
  message(FATAL_ERROR "the old-include-form check failed for another reason than the missing header:\n${_old_form_output}")
endif()
message(STATUS "blockwork: <framework/system.h> does not resolve (as required); <blockwork/framework/...> does")
