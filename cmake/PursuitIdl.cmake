# pursuit_idl_library(<target> <idl>): generates the wire types of <idl> at build time with the generator of
# the chosen vendor (fastddsgen for Fast DDS, idlc for Cyclone DDS) and builds them into a static library
# target. The generated code lives in the build tree only. Both generators embed the types' XTypes
# descriptions, so that tools that do not link the generated code discover them from the wire: idlc its
# type information, fastddsgen (-typeobject) a <name>TypeObject.cxx whose register<name>Types() the Fast DDS
# backend calls before it registers a type.
function(pursuit_idl_library target idl)
  get_filename_component(name "${idl}" NAME_WE)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${target}_generated")
  if(PURSUIT_DDS STREQUAL "fastdds")
    find_program(PURSUIT_FASTDDSGEN fastddsgen REQUIRED)
    set(sources "${out}/${name}.cxx" "${out}/${name}PubSubTypes.cxx" "${out}/${name}TypeObject.cxx")
    add_custom_command(
      OUTPUT ${sources} "${out}/${name}.h" "${out}/${name}PubSubTypes.h" "${out}/${name}TypeObject.h"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${out}"
      COMMAND ${PURSUIT_FASTDDSGEN} -d "${out}" -replace -typeobject "${idl}" > "${out}/fastddsgen.log"
      DEPENDS "${idl}"
      COMMENT "fastddsgen ${name}.idl"
      VERBATIM)
    add_library(${target} STATIC ${sources})
    target_link_libraries(${target} PUBLIC fastrtps fastcdr)
    # C++17: the type objects include fastrtps/types/TypesBase.h, whose operator==(T, ReturnCode_t) makes
    # fastcdr's own comparisons ambiguous under C++20's reversed candidates (generated code: `using
    # namespace eprosima::fastrtps::types` at file scope). Nothing of ours includes <name>TypeObject.h.
    set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
  else()
    find_program(PURSUIT_IDLC idlc REQUIRED)
    set(sources "${out}/${name}.c")
    add_custom_command(
      OUTPUT ${sources} "${out}/${name}.h"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${out}"
      COMMAND ${PURSUIT_IDLC} -o "${out}" "${idl}"
      DEPENDS "${idl}"
      COMMENT "idlc ${name}.idl"
      VERBATIM)
    add_library(${target} STATIC ${sources})
    target_link_libraries(${target} PUBLIC CycloneDDS::ddsc)
  endif()
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -w)  # generated code: its warnings are not ours
  target_include_directories(${target} SYSTEM PUBLIC "$<BUILD_INTERFACE:${out}>")
endfunction()
