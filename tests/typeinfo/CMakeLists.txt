# Type discovery from the wire (docs/inspect.md): pursuit_typeinfo, built on this tree's vendor API and
# linking none of our generated code, finds each of the 7 topics of a running `pursuit launch`, resolves its
# type and decodes samples (run_typeinfo.sh checks them). The same-vendor case reads this tree's run with this
# tree's program; the other-vendor case reads it with the other tree's program (Cyclone reading Fast DDS
# in the Fast DDS tree, Fast DDS reading Cyclone in the Cyclone tree).
if(PURSUIT_DDS STREQUAL "fastdds")
  add_executable(pursuit_typeinfo fastdds_typeinfo.cpp)
  target_link_libraries(pursuit_typeinfo PRIVATE fastrtps fastcdr)
  # C++17: fastrtps/types' operator==(T, ReturnCode_t) is ambiguous under C++20 (cmake/PursuitIdl.cmake).
  set_target_properties(pursuit_typeinfo PROPERTIES CXX_STANDARD 17)
else()
  add_executable(pursuit_typeinfo cyclonedds_typeinfo.cpp)
  target_link_libraries(pursuit_typeinfo PRIVATE CycloneDDS::ddsc)
endif()
function(pursuit_typeinfo_test name reader reader_vendor world_vendor)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_typeinfo.sh --exe $<TARGET_FILE:pursuit>
           --reader ${reader} --reader-vendor ${reader_vendor} --world-vendor ${world_vendor})
  set_tests_properties(${name} PROPERTIES LABELS "integration;dds" TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endfunction()
pursuit_typeinfo_test(dds.typeinfo_same_vendor $<TARGET_FILE:pursuit_typeinfo> ${PURSUIT_DDS} ${PURSUIT_DDS})
if(PURSUIT_OTHER_EXE)
  get_filename_component(other_build "${PURSUIT_OTHER_EXE}" DIRECTORY)
  pursuit_typeinfo_test(dds.typeinfo_other_vendor ${other_build}/../tests/typeinfo/pursuit_typeinfo
                        ${PURSUIT_OTHER_DDS} ${PURSUIT_DDS})
else()  # not configured for it: the test fails and says why, as dds.mixed_vendor
  add_test(NAME dds.typeinfo_other_vendor COMMAND ${CMAKE_COMMAND} -E false)
  set_tests_properties(dds.typeinfo_other_vendor PROPERTIES LABELS "integration;dds"
                       ENVIRONMENT "REASON=PURSUIT_OTHER_EXE is not set: configure with the other vendor's pursuit")
endif()
