add_library(pursuit_runtime
  src/results.cpp
  src/spawn.cpp
  src/refusal_log.cpp
  src/trace.cpp
  src/world_server.cpp
  src/world_setup.cpp
  src/world_roster.cpp
  src/world_presence.cpp
  src/observer_wait.cpp
  src/world_trace.cpp
  src/state_sender.cpp
  src/task_epochs.cpp
  src/episode_metrics.cpp
  src/intent_check.cpp
  src/tick_intents.cpp
  src/agent_node.cpp
  src/agent_roles.cpp
  src/joining.cpp
)
add_library(pursuit::runtime ALIAS pursuit_runtime)
target_include_directories(pursuit_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_runtime PUBLIC pursuit::bus pursuit::agents pursuit::coordinator pursuit::world
                      nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog)
pursuit_export_module(pursuit_runtime)
