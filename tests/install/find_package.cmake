# The installed library (DESIGN §8): `cmake --install` of this build tree into an empty prefix, the files a
# user reads there, then examples/solve_coalition configured with only that prefix (find_package(pursuit
# CONFIG)), built with the tree's compiler, run, and its output checked against DESIGN §4's worked example.
# Fails on the first step that goes wrong, naming it.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DVENDOR=fastdds|cyclonedds -DCXX=... -DLIBDIR=lib
#         -P find_package.cmake     (LIBDIR: the tree's CMAKE_INSTALL_LIBDIR)
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR VENDOR CXX LIBDIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "find_package.cmake: -D${var}=... is required")
  endif()
endforeach()
set(prefix "${WORK_DIR}/prefix")
set(example_build "${WORK_DIR}/solve_coalition")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

# What the packages promise: the executable, the data, the headers, the CMake package.
foreach(file bin/pursuit share/pursuit/scenarios/paper.yaml share/pursuit/config/${VENDOR}/localhost.xml
             share/pursuit/idl/pursuit.idl include/pursuit/coordinator/coalition.hpp include/pursuit/dds/dds_bus.hpp
             ${LIBDIR}/cmake/pursuit/pursuitConfig.cmake
             ${LIBDIR}/cmake/pursuit/pursuitConfigVersion.cmake
             ${LIBDIR}/cmake/pursuit/pursuitTargets.cmake)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "cmake --install put no ${file} into ${prefix}")
  endif()
endforeach()
# No header of the build tree or the generated wire types: nothing above dds/ sees a vendor header.
file(GLOB_RECURSE generated "${prefix}/include/*pursuitPubSubTypes*" "${prefix}/include/pursuit.h")
if(generated)
  message(FATAL_ERROR "generated IDL headers were installed: ${generated}")
endif()
file(READ "${prefix}/${LIBDIR}/cmake/pursuit/pursuitTargets.cmake" targets)
foreach(path "${SOURCE_DIR}" "${BUILD_DIR}")
  string(FIND "${targets}" "${path}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "pursuitTargets.cmake names ${path}: the installed package would depend on this tree")
  endif()
endforeach()

run("pursuit --version (installed)" "${prefix}/bin/pursuit" --version)
if(NOT output MATCHES "^pursuit [0-9.]+ \\(${VENDOR} ")
  message(FATAL_ERROR "installed pursuit --version does not name ${VENDOR}: ${output}")
endif()

# A program outside the tree, which sees nothing of it but the prefix.
run("configure examples/solve_coalition" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/solve_coalition"
    -B "${example_build}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
file(STRINGS "${example_build}/CMakeCache.txt" found REGEX "^pursuit_DIR:")
if(NOT found STREQUAL "pursuit_DIR:PATH=${prefix}/${LIBDIR}/cmake/pursuit")
  message(FATAL_ERROR "find_package(pursuit) found another package than the one installed here: ${found}")
endif()
run("build examples/solve_coalition" ${CMAKE_COMMAND} --build "${example_build}")
run("run solve_coalition" "${example_build}/solve_coalition")
message(STATUS "solve_coalition:\n${output}")

# DESIGN §4: 3150 coalitions; {0: [0,2,4,8], 1: [3,6,7,9]}, TSD 0.440907; with Tying({5,6,7,9}, 1) = 0.5,
# {0: [0,2,3,4], 1: [5,6,7,9]}, TSD 0.517611; and the ten pursuers agree on the first.
foreach(expected
        "exact: evader 0: 0 2 4 8 | evader 1: 3 6 7 9 | TSD 0.440907 | 3150 coalitions"
        "exact with Tying({5,6,7,9}, 1) = 0.5: evader 0: 0 2 3 4 | evader 1: 5 6 7 9 | TSD 0.517611"
        "agreement: 10 pursuers decided in round 0: evader 0: 0 2 4 8 | evader 1: 3 6 7 9 | TSD 0.440907"
        "dds: ${VENDOR} ")
  string(FIND "${output}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "solve_coalition did not print \"${expected}\":\n${output}")
  endif()
endforeach()
