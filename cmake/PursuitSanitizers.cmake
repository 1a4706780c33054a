# Sanitizer and fuzzing trees (docs/reliability.md). PURSUIT_SANITIZE instruments every target of the tree
# (our code only: the vendor, yaml-cpp and spdlog stay as Debian built them); PURSUIT_FUZZ adds libFuzzer's
# coverage to every target and builds tests/fuzz. Both keep assertions: a build type that defines NDEBUG
# stops the configure.
set(PURSUIT_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread | empty (none)")
option(PURSUIT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(PURSUIT_SANITIZE OR PURSUIT_FUZZ)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" type)
  if("${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${type}}" MATCHES "NDEBUG")
    message(FATAL_ERROR "PURSUIT_SANITIZE/PURSUIT_FUZZ keep assertions on: CMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} "
                        "defines NDEBUG (use Debug, or RelWithDebInfo with CMAKE_CXX_FLAGS_RELWITHDEBINFO='-O1 -g')")
  endif()
endif()
if(PURSUIT_SANITIZE)
  if(NOT PURSUIT_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "PURSUIT_SANITIZE='${PURSUIT_SANITIZE}': choose address,undefined or thread")
  endif()
  # A finding stops the test that hit it (UBSan would otherwise print and carry on).
  add_compile_options(-fsanitize=${PURSUIT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${PURSUIT_SANITIZE})
  message(STATUS "pursuit: sanitizers ${PURSUIT_SANITIZE}")
endif()
if(PURSUIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PURSUIT_FUZZ needs clang (libFuzzer): configure with CC=clang-14 CXX=clang++-14")
  endif()
  if(NOT PURSUIT_DDS STREQUAL "fastdds")
    message(FATAL_ERROR "PURSUIT_FUZZ decodes the wire with Fast DDS's type support: configure with -DPURSUIT_DDS=fastdds")
  endif()
  # Coverage for libFuzzer in every library; the fuzz executables link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
