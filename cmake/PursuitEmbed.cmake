# Builds a file into the executable: `cmake -DINPUT=page.html -DOUTPUT=page.cpp -DNAMESPACE=pursuit::view
# -DFUNCTION=pageHtml -P PursuitEmbed.cmake` writes a C++ source whose FUNCTION() returns INPUT's bytes as a
# std::string_view. Run at build time (pursuit_embed_file), so an edit of INPUT rebuilds it; the output is
# a build product, never committed.
if(DEFINED INPUT)
  file(READ "${INPUT}" hex HEX)
  file(SIZE "${INPUT}" size)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)"
                       "\\1\n" bytes "${bytes}")
  file(WRITE "${OUTPUT}.tmp"
       "// Generated from ${INPUT} by cmake/PursuitEmbed.cmake; do not edit.\n"
       "#include <string_view>\n"
       "namespace ${NAMESPACE} {\n"
       "namespace { const unsigned char kBytes[] = {\n${bytes}0x00};\n}\n"
       "std::string_view ${FUNCTION}() { return {reinterpret_cast<const char*>(kBytes), ${size}}; }\n"
       "}  // namespace ${NAMESPACE}\n")
  file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
  return()
endif()

# pursuit_embed_file(<target> <input> <namespace> <function>): adds the generated source to <target>.
function(pursuit_embed_file target input namespace function)
  get_filename_component(name "${input}" NAME_WE)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/embedded_${name}.cpp")
  add_custom_command(OUTPUT "${output}"
                     COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DNAMESPACE=${namespace}
                             -DFUNCTION=${function} -P ${PROJECT_SOURCE_DIR}/cmake/PursuitEmbed.cmake
                     DEPENDS "${input}" ${PROJECT_SOURCE_DIR}/cmake/PursuitEmbed.cmake
                     COMMENT "Embedding ${input}")
  target_sources(${target} PRIVATE "${output}")
endfunction()
