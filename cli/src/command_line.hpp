// The command line of the `pursuit` executable: each subcommand and its options (CLI11), parsed into the
// argument structs of the cli library. main's thread only, before anything runs.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/cli/report_command.hpp"
#include "pursuit/cli/sim_runs.hpp"
#include "pursuit/cli/solve_command.hpp"

namespace pursuit::cli {

struct SimArgs {
  std::string scenario;
  std::uint32_t episodes = 1;
  std::vector<std::string> coalitions;
  std::string planner;      // every method's (default: YAMAM the scenario's, AGR `agr_planner`)
  std::string agr_planner;  // AGR's (default: shortest, the paper's MDP planner; or `planner` when given)
  std::optional<std::uint64_t> seed;
  std::string spawn = "scenario";
  std::string out;
  bool quiet = false;
  TimingLines timing = TimingLines::kNone;  // --timing, --timing-episodes
};

// Each add*Command declares one subcommand and its options, parsed into the struct it is given (which must
// outlive the parse); it returns the subcommand's App, which says whether it was given.
CLI::App* addSimCommand(CLI::App& app, SimArgs& sim);
CLI::App* addReportCommand(CLI::App& app, ReportOptions& report);
CLI::App* addSolveCommand(CLI::App& app, SolveOptions& solve);
CLI::App* addWorldCommand(CLI::App& app, WorldArgs& world);
CLI::App* addAgentCommand(CLI::App& app, AgentArgs& agent);
CLI::App* addLaunchCommand(CLI::App& app, LaunchArgs& launch, std::string& restart);  // restart: --restart
CLI::App* addViewCommand(CLI::App& app, ViewArgs& view);
CLI::App* addReplayCommand(CLI::App& app, ReplayArgs& replay);
CLI::App* addRecordCommand(CLI::App& app, ViewArgs& record);  // a faceless view with --record

}  // namespace pursuit::cli
