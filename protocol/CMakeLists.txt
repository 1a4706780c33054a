# pursuit::protocol: the messages the agents, the world and the bus exchange (one struct per IDL type), the
# topics and the IDL's bounds. Uses only pursuit::core.
add_library(pursuit_protocol src/messages.cpp src/map_cells.cpp)
add_library(pursuit::protocol ALIAS pursuit_protocol)
target_include_directories(pursuit_protocol PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_protocol PUBLIC pursuit::core)
pursuit_export_module(pursuit_protocol)
