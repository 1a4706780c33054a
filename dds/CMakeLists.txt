add_library(pursuit_bus
  src/memory_bus.cpp
)
add_library(pursuit::bus ALIAS pursuit_bus)
target_include_directories(pursuit_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pursuit_bus PUBLIC pursuit::coordinator)
