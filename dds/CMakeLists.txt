add_library(pursuit_bus
  src/memory_bus.cpp
  src/validate.cpp
)
add_library(pursuit::bus ALIAS pursuit_bus)
target_include_directories(pursuit_bus PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_bus PUBLIC pursuit::core pursuit::protocol)  # Status; the messages
pursuit_export_module(pursuit_bus)

# The wire types and the backend of the vendor chosen by PURSUIT_DDS; nothing else includes a vendor header.
pursuit_idl_library(pursuit_idl "${PROJECT_SOURCE_DIR}/idl/pursuit.idl")
if(PURSUIT_DDS STREQUAL "fastdds")
  add_library(pursuit_dds src/network.cpp src/security.cpp src/dds_bus.cpp fastdds/fastdds_bus.cpp
              fastdds/convert.cpp)
  if(PURSUIT_FASTDDS_TID_CACHE)
    target_sources(pursuit_dds PRIVATE fastdds/tid_cache.cpp)
    target_compile_definitions(pursuit_dds PRIVATE PURSUIT_FASTDDS_TID_CACHE=1)
  endif()
else()
  add_library(pursuit_dds src/network.cpp src/security.cpp src/dds_bus.cpp cyclonedds/cyclonedds_bus.cpp
              cyclonedds/convert.cpp)
  # Cyclone loads its DDS Security plugins with dlopen; Debian keeps them off the library path.
  find_library(PURSUIT_CYCLONE_SECURITY_AUTH NAMES dds_security_auth PATH_SUFFIXES libddsc0debian)
  if(PURSUIT_CYCLONE_SECURITY_AUTH)
    get_filename_component(security_dir "${PURSUIT_CYCLONE_SECURITY_AUTH}" DIRECTORY)
    target_compile_definitions(pursuit_dds PRIVATE PURSUIT_CYCLONE_SECURITY_DIR="${security_dir}/")
  else()
    message(WARNING "Cyclone DDS security plugins (libdds_security_auth.so) not found: --secure will fail at run time")
  endif()
endif()
add_library(pursuit::dds ALIAS pursuit_dds)
target_include_directories(pursuit_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# OpenSSL checks the --secure files before DDS starts (security.hpp).
find_package(OpenSSL REQUIRED)
target_link_libraries(pursuit_dds PUBLIC pursuit::bus PRIVATE pursuit_idl spdlog::spdlog OpenSSL::Crypto)
pursuit_export_module(pursuit_dds)
# The generated wire types are static and private to pursuit::dds, so a program that links the installed
# pursuit::dds links them too: they are installed in the export set (pursuit::idl), without headers.
pursuit_export_module(pursuit_idl NO_HEADERS)
