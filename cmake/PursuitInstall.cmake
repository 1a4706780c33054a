# Install rules (DESIGN §8, "Packaging"). Two components, one .deb each (cmake/PursuitPackage.cmake):
#   runtime      bin/pursuit, share/pursuit/{scenarios,config,idl}
#   development  the modules' static libraries, their public headers and the CMake package `pursuit`
#                (find_package(pursuit CONFIG) -> pursuit::world, pursuit::coordinator, ...)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PURSUIT_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/pursuit")

# pursuit_export_module(<target> [NO_HEADERS]): <target> (pursuit_<name>) joins the export set as
# pursuit::<name>, and the include/pursuit/ of its folder is installed as its public headers (NO_HEADERS: it
# has none, e.g. the generated wire types, which only pursuit::dds links). The target names its include
# directory as $<BUILD_INTERFACE:...> itself; the installed one is added here.
function(pursuit_export_module target)
  cmake_parse_arguments(MODULE "NO_HEADERS" "" "" ${ARGN})
  string(REGEX REPLACE "^pursuit_" "" name "${target}")
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT pursuitTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  if(NOT MODULE_NO_HEADERS)
    target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/include/pursuit" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            COMPONENT development)
  endif()
endfunction()

# What the root CMakeLists.txt installs once every module has joined the export set.
function(pursuit_install_package)
  install(TARGETS pursuit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/scenarios/" DESTINATION ${CMAKE_INSTALL_DATADIR}/pursuit/scenarios
          COMPONENT runtime)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/config/" DESTINATION ${CMAKE_INSTALL_DATADIR}/pursuit/config
          COMPONENT runtime)
  install(FILES "${PROJECT_SOURCE_DIR}/idl/pursuit.idl" DESTINATION ${CMAKE_INSTALL_DATADIR}/pursuit/idl
          COMPONENT runtime)

  install(EXPORT pursuitTargets NAMESPACE pursuit:: FILE pursuitTargets.cmake
          DESTINATION ${PURSUIT_CMAKE_INSTALL_DIR} COMPONENT development)
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/pursuitConfig.cmake.in"
                                "${PROJECT_BINARY_DIR}/pursuitConfig.cmake"
                                INSTALL_DESTINATION ${PURSUIT_CMAKE_INSTALL_DIR})
  # 0.x: a new minor version may change the API, so only the same minor version is compatible.
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/pursuitConfigVersion.cmake"
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/pursuitConfig.cmake" "${PROJECT_BINARY_DIR}/pursuitConfigVersion.cmake"
          DESTINATION ${PURSUIT_CMAKE_INSTALL_DIR} COMPONENT development)
endfunction()
