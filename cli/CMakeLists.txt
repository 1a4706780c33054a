add_library(pursuit_app
  src/simulation.cpp
  src/solve_command.cpp
  src/files.cpp
  src/process_commands.cpp
  src/world_command.cpp
  src/agent_command.cpp
  src/launch_command.cpp
  src/supervisor.cpp
  src/view_command.cpp
  src/view_faces.cpp
  src/replay_command.cpp
  src/replay_pacing.cpp
  src/replay_recording.cpp
  src/progress.cpp
  src/report_command.cpp
  src/report_runs.cpp
  src/report_table.cpp
  src/report_data.cpp
  src/report_plot.cpp
  src/sim_runs.cpp
)
add_library(pursuit::app ALIAS pursuit_app)
target_include_directories(pursuit_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pursuit_app PUBLIC pursuit::core pursuit::view pursuit::runtime pursuit::dds pursuit::bus pursuit::agents pursuit::coordinator pursuit::world
                      nlohmann_json::nlohmann_json
                      PRIVATE spdlog::spdlog)

add_executable(pursuit src/main.cpp src/command_line.cpp)
target_compile_definitions(pursuit PRIVATE PURSUIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(pursuit PRIVATE pursuit::app CLI11::CLI11 spdlog::spdlog)
