# The view's faces (DESIGN §8): the model of the run they draw, the page's frames, the HTTP/WebSocket server
# (Boost.Beast, header-only), the terminal (ncurses) and the page itself, built into the library. Used by
# the `pursuit` executable only; not part of the installed CMake package (docs/decisions.md).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
set(CURSES_NEED_NCURSES TRUE)
set(CURSES_NEED_WIDE TRUE)
find_package(Curses REQUIRED)

add_library(pursuit_view
  src/run_model.cpp
  src/frames.cpp
  src/web_server.cpp
  src/web_endpoint.cpp
  src/web_http.cpp
  src/web_socket.cpp
  src/web_foxglove.cpp
  src/web_foxglove_protocol.cpp
  src/terminal.cpp
  src/terminal_layout.cpp
  src/terminal_grid.cpp
  src/terminal_panel.cpp
  src/terminal_probe.cpp
  src/channels.cpp
  src/viz_schemas.cpp
  src/viz.cpp
  src/viz_json.cpp
  src/cdr.cpp
  src/mcap_writer.cpp
  src/mcap_reader.cpp
)
# The recordings' Header names the writer: "pursuit <version>".
set_source_files_properties(src/mcap_writer.cpp PROPERTIES COMPILE_DEFINITIONS PURSUIT_VERSION="${PROJECT_VERSION}")
add_library(pursuit::view ALIAS pursuit_view)
pursuit_embed_file(pursuit_view ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html pursuit::view pageHtml)
pursuit_embed_file(pursuit_view ${PROJECT_SOURCE_DIR}/idl/pursuit.idl pursuit::view idlText)
# The DDS vendor built in, for the Foxglove serverInfo's metadata (only that file differs between trees).
set_source_files_properties(src/web_foxglove_protocol.cpp PROPERTIES
                            COMPILE_DEFINITIONS PURSUIT_VENDOR="${PURSUIT_DDS}")
target_include_directories(pursuit_view PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(pursuit_view SYSTEM PRIVATE ${Boost_INCLUDE_DIRS} ${CURSES_INCLUDE_DIRS})
target_link_libraries(pursuit_view PUBLIC pursuit::core pursuit::protocol pursuit::runtime
                      PRIVATE nlohmann_json::nlohmann_json Threads::Threads ${CURSES_LIBRARIES})
