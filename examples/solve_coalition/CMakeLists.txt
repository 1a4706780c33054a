# solve_coalition: a program outside the pursuit tree, built against the installed CMake package.
#   cmake -S examples/solve_coalition -B build/solve_coalition -DCMAKE_PREFIX_PATH=<prefix of the install>
#   cmake --build build/solve_coalition && build/solve_coalition/solve_coalition
# (tests/install/find_package.cmake does exactly this against a tree installed into a temporary prefix.)
cmake_minimum_required(VERSION 3.25)
project(solve_coalition LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pursuit 0.1 CONFIG REQUIRED)
message(STATUS "solve_coalition: pursuit ${pursuit_VERSION} (${pursuit_DDS} ${pursuit_DDS_VERSION}) from ${pursuit_DIR}")
# Every module is a target of the package, whether this program links it or not.
foreach(module world coordinator agents bus dds runtime)
  if(NOT TARGET pursuit::${module})
    message(FATAL_ERROR "the pursuit package in ${pursuit_DIR} has no target pursuit::${module}")
  endif()
endforeach()

add_executable(solve_coalition main.cpp)
# pursuit::dds is static and links the generated wire types and the vendor privately: ddsVendor() pulls in
# the vendor's backend, so this link needs all of it.
target_link_libraries(solve_coalition PRIVATE pursuit::coordinator pursuit::dds)
