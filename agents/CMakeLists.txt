add_library(pursuit_agents
  src/capture_slots.cpp
  src/path_guide.cpp
  src/planner.cpp
  src/agents.cpp
  src/situation_cache.cpp
)
add_library(pursuit::agents ALIAS pursuit_agents)
target_include_directories(pursuit_agents PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_agents PUBLIC pursuit::coordinator pursuit::world Eigen3::Eigen)
pursuit_export_module(pursuit_agents)
