# Installs headers, libraries and a CMake package config so a downstream
# project can find_package(blockwork) and link blockwork::framework etc.
include(CMakePackageConfigHelpers)

set(_bw_targets blockwork_framework blockwork_blocks blockwork_robot blockwork_io)
if(TARGET blockwork_diagrams)
  list(APPEND _bw_targets blockwork_diagrams)
endif()
foreach(t blockwork_studies blockwork_studies_mpi)
  if(TARGET ${t})
    list(APPEND _bw_targets ${t})
  endif()
endforeach()
install(TARGETS ${_bw_targets} EXPORT blockworkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Headers go to <prefix>/include/blockwork/<folder>/ and the targets add only
# <prefix>/include to a user's include path, so they are included as
# <blockwork/framework/system.h> and never collide with another library's
# framework/ or blocks/. Sub-folders of framework/ hold its private parts
# (the SUNDIALS back-ends; SUNDIALS is a private dependency) and are not
# installed, except analysis/ (Linearize), which is public.
set(_bw_header_dirs framework framework/analysis blocks blocks/robot diagrams io studies studies/mpi)
foreach(group IN LISTS BLOCKWORK_LIBRARY_GROUPS)
  list(APPEND _bw_header_dirs blocks/${group})
endforeach()
foreach(dir IN LISTS _bw_header_dirs)
  file(GLOB _headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.h)
  if(_headers)
    install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/blockwork/${dir})
  endif()
endforeach()

# The optimized SUNDIALS (static, from the cache of scripts/sundials.sh)
# goes with the package, into a private folder, so that the installed
# package neither refers to nor needs the cache; its CMake package is
# relocatable (paths relative to its own folder).
set(BLOCKWORK_SUNDIALS_HINT "")
if(BLOCKWORK_SUNDIALS_OPTIMIZED)
  get_filename_component(_bw_sundials_prefix "${SUNDIALS_DIR}/../../.." ABSOLUTE)
  install(DIRECTORY ${_bw_sundials_prefix}/lib ${_bw_sundials_prefix}/include
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/blockwork/sundials)
  set(BLOCKWORK_SUNDIALS_HINT "HINTS \"\${_blockwork_prefix}/${CMAKE_INSTALL_LIBDIR}/blockwork/sundials\" NO_DEFAULT_PATH")
endif()

set(_bw_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/blockwork)
install(EXPORT blockworkTargets NAMESPACE blockwork:: DESTINATION ${_bw_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/blockworkConfig.cmake.in
  ${PROJECT_BINARY_DIR}/blockworkConfig.cmake INSTALL_DESTINATION ${_bw_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/blockworkConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/blockworkConfig.cmake ${PROJECT_BINARY_DIR}/blockworkConfigVersion.cmake
  DESTINATION ${_bw_cmake_dir})
