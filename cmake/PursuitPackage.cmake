# CPack: one Debian package per component and vendor (docs/decisions.md, "Packages"):
#   pursuit-<vendor>      bin/pursuit, the scenarios, the DDS profiles, the IDL          (component runtime)
#   pursuit-<vendor>-dev  the static libraries, the headers, the CMake package `pursuit`  (component development)
# `cpack -G DEB` in a build tree (./run.sh package does both trees). Depends are computed, never typed: the
# runtime package's by dpkg-shlibdeps from what bin/pursuit links, plus the package of what it dlopens; the
# -dev package's from the Debian packages that own the CMake packages pursuitConfig.cmake finds.
# The two vendors' packages install the same files, so each Provides, Conflicts with and Replaces the
# virtual package (pursuit, pursuit-dev): one vendor at a time, and installing the other swaps them.

set(PURSUIT_PACKAGE_CONTACT "pursuit developers <pursuit@example.org>" CACHE STRING
    "Maintainer field of the Debian packages")

# pursuit_deb_owner(<out> <path>): "<package> (>= <installed version>)" of the Debian package that owns
# <path>, or empty when there is no dpkg or no package owns it.
function(pursuit_deb_owner out path)
  set(${out} "" PARENT_SCOPE)
  find_program(PURSUIT_DPKG_QUERY dpkg-query)
  if(NOT PURSUIT_DPKG_QUERY OR NOT EXISTS "${path}")
    return()
  endif()
  file(REAL_PATH "${path}" real)
  foreach(candidate IN ITEMS "${path}" "${real}")
    execute_process(COMMAND ${PURSUIT_DPKG_QUERY} -S "${candidate}" OUTPUT_VARIABLE owner
                    RESULT_VARIABLE rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(rc EQUAL 0 AND owner MATCHES "^([^:, ]+)(:[a-z0-9]+)?: ")
      set(package "${CMAKE_MATCH_1}")
      execute_process(COMMAND ${PURSUIT_DPKG_QUERY} -W -f=\${Version} "${package}" OUTPUT_VARIABLE version
                      RESULT_VARIABLE rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(rc EQUAL 0 AND version)
        set(${out} "${package} (>= ${version})" PARENT_SCOPE)
      else()
        set(${out} "${package}" PARENT_SCOPE)
      endif()
      return()
    endif()
  endforeach()
endfunction()

# pursuit_deb_depends(<out> <path>...): the owners of the paths, deduplicated, comma-separated; a path no
# package owns is a warning (a package built here would lack that dependency).
function(pursuit_deb_depends out)
  set(depends "")
  foreach(path IN LISTS ARGN)
    if(NOT path OR NOT EXISTS "${path}")
      message(WARNING "pursuit packages: a dependency's CMake file is unknown ('${path}'): it is missing from Depends")
      continue()
    endif()
    pursuit_deb_owner(owner "${path}")
    if(owner)
      list(APPEND depends "${owner}")
    else()
      message(WARNING "pursuit packages: no Debian package owns ${path}: its package is missing from Depends")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES depends)
  list(JOIN depends ", " depends)
  set(${out} "${depends}" PARENT_SCOPE)
endfunction()

set(CPACK_PACKAGE_NAME pursuit)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "${PURSUIT_PACKAGE_CONTACT}")
set(CPACK_GENERATOR DEB)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # dpkg-shlibdeps (dpkg-dev)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "pursuit-${PURSUIT_DDS}")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
# The first line of a description is its synopsis (no CPACK_PACKAGE_DESCRIPTION_SUMMARY, which CPack would
# put before every component's); CPack indents the others.
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
    "Decentralized multi-agent pursuit-evasion over DDS (${PURSUIT_DDS} ${PURSUIT_DDS_VERSION})
The pursuit executable (world, agents, launch, view, sim, solve, report, ...),
the scenarios of /usr/share/pursuit/scenarios, the DDS profiles of
/usr/share/pursuit/config and the wire types /usr/share/pursuit/idl/pursuit.idl.")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_PROVIDES pursuit)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONFLICTS pursuit)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_REPLACES pursuit)
# Cyclone DDS loads its security plugins with dlopen (dds/CMakeLists.txt), which dpkg-shlibdeps cannot see:
# their package is added unless it is the one that holds libddsc already.
if(PURSUIT_DDS STREQUAL "cyclonedds" AND PURSUIT_CYCLONE_SECURITY_AUTH)
  get_target_property(ddsc_location CycloneDDS::ddsc LOCATION)
  pursuit_deb_owner(plugins_owner "${PURSUIT_CYCLONE_SECURITY_AUTH}")
  pursuit_deb_owner(ddsc_owner "${ddsc_location}")
  if(plugins_owner AND NOT plugins_owner STREQUAL ddsc_owner)
    set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "${plugins_owner}")
  endif()
endif()

set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME "pursuit-${PURSUIT_DDS}-dev")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_DESCRIPTION
    "pursuit libraries and headers for C++ (${PURSUIT_DDS} ${PURSUIT_DDS_VERSION})
Static libraries, public headers and the CMake package of pursuit:
find_package(pursuit CONFIG) gives pursuit::world, pursuit::coordinator,
pursuit::agents, pursuit::bus, pursuit::dds and pursuit::runtime.")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_PROVIDES pursuit-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_CONFLICTS pursuit-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_REPLACES pursuit-dev)
# The packages of what pursuitConfig.cmake finds (find_dependency), in the same order.
set(dev_dependency_files "${Eigen3_CONFIG}" "${nlohmann_json_CONFIG}" "${yaml-cpp_CONFIG}" "${spdlog_CONFIG}"
    "${OPENSSL_INCLUDE_DIR}/openssl/ssl.h")
if(PURSUIT_DDS STREQUAL "fastdds")
  list(APPEND dev_dependency_files "${fastcdr_CONFIG}" "${fastrtps_CONFIG}")
else()
  list(APPEND dev_dependency_files "${CycloneDDS_CONFIG}")
endif()
pursuit_deb_depends(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS ${dev_dependency_files})

include(CPack)
cpack_add_component(runtime DISPLAY_NAME "pursuit" DESCRIPTION "The pursuit executable and its data")
cpack_add_component(development DISPLAY_NAME "pursuit development files"
                    DESCRIPTION "Static libraries, headers and the CMake package")
