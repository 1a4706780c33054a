add_library(pursuit_world
  src/grid.cpp
  src/geodesic.cpp
  src/target_search.cpp
  src/rng.cpp
  src/game.cpp
  src/evader_policy.cpp
  src/scenario.cpp
  src/scenario_description.cpp
)
add_library(pursuit::world ALIAS pursuit_world)
target_include_directories(pursuit_world PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_world PUBLIC pursuit::core PRIVATE yaml-cpp)
pursuit_export_module(pursuit_world)
