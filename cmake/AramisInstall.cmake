# Install rules and the exported CMake package (docs/install.md).
#   cmake --install BUILD --prefix PREFIX
# places the programs in PREFIX/bin, the models and shaders in PREFIX/share/aramis (where dataDir() looks,
# docs/architecture.md), the headers in PREFIX/include/aramis, the layer libraries in PREFIX/lib and the package
# in PREFIX/lib/cmake/aramis, so that a lab's own tool does
#   find_package(aramis REQUIRED)   target_link_libraries(tool PRIVATE aramis::kinematics)   (or aramis::core)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ARAMIS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/aramis)
set(ARAMIS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/aramis)

# Exported: the headless layers, aramis::core and aramis::osmesa (the Coin views and the Qt GUI are the
# application's, not a library for others).
get_property(_aramis_layers GLOBAL PROPERTY ARAMIS_LAYERS)
set(_aramis_exported aramis_core)
foreach(_layer IN LISTS _aramis_layers)
  if(NOT _layer MATCHES "^(view|gui)$")
    list(APPEND _aramis_exported aramis_${_layer})
  endif()
endforeach()
install(TARGETS ${_aramis_exported} EXPORT aramisTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/aramis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "view" EXCLUDE)
install(EXPORT aramisTargets NAMESPACE aramis:: DESTINATION ${ARAMIS_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aramisConfig.cmake.in
  ${PROJECT_BINARY_DIR}/aramisConfig.cmake
  INSTALL_DESTINATION ${ARAMIS_INSTALL_CMAKEDIR}
  PATH_VARS ARAMIS_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aramisConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aramisConfig.cmake ${PROJECT_BINARY_DIR}/aramisConfigVersion.cmake
  DESTINATION ${ARAMIS_INSTALL_CMAKEDIR})

# The programs, and the data they read.
set(_aramis_programs aramis-cli aramis-simrobot aramis-forced aramis-simamp aramis-simkuka synth-demo setup-reach)
if(TARGET aramis)
  list(APPEND _aramis_programs aramis)
endif()
install(TARGETS ${_aramis_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/shaders DESTINATION ${ARAMIS_INSTALL_DATADIR})
