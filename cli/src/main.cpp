// The `pursuit` executable: subcommands glue the layers together (DESIGN §8).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "command_line.hpp"
#include "pursuit/cli/exit_codes.hpp"
#include "pursuit/cli/sim_runs.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/world/scenario.hpp"

namespace {

using pursuit::cli::kUsageError;

int runSim(const pursuit::cli::SimArgs& args) {
  auto loaded = pursuit::world::loadScenarioFile(args.scenario);
  if (!loaded) {
    std::cerr << "pursuit sim: " << loaded.error().message << "\n";
    return kUsageError;
  }
  const pursuit::world::Scenario base = std::move(loaded).value();
  pursuit::cli::MethodRunsOptions plan;
  plan.methods = args.coalitions;
  if (plan.methods.empty()) plan.methods.push_back(base.coalition.method);
  plan.planner = args.planner;
  plan.agr_planner = args.agr_planner;
  plan.episodes = args.episodes;
  plan.seed = args.seed.value_or(base.seed);
  plan.random_spawn = args.spawn == "random";
  plan.out = args.out;
  plan.quiet = args.quiet;
  plan.timing = args.timing;
  plan.on_start = [&](const pursuit::cli::SimOptions& o, const pursuit::world::Scenario& scenario) {
    spdlog::info("sim: {} episodes of '{}' with {} / {}, seed {}, spawn {}", o.episodes, scenario.name,
                 o.coalition, scenario.planner.kind, o.seed, args.spawn);
  };
  const pursuit::cli::MethodRuns played = pursuit::cli::playMethodRuns(base, plan);
  if (!played.status) {
    std::cerr << "pursuit sim: " << played.status.error().message << "\n";
    return played.unwritten ? 1 : kUsageError;
  }
  std::cout << "Table 1 (" << base.name << ", spawn " << args.spawn << ", " << args.episodes
            << " episodes, seed " << plan.seed << ")\n"
            << pursuit::cli::formatTable1(played.runs);
  return 0;
}

// `launch` once parsed: its own path and log level for the children, and its --restart policy.
int runLaunchCommand(pursuit::cli::LaunchArgs& launch, const std::string& restart,
                     const std::string& log_level) {
  std::error_code ec;
  launch.self = std::filesystem::canonical("/proc/self/exe", ec).string();
  launch.log_level = log_level;
  auto policy = pursuit::cli::parseRestartPolicy(restart);
  if (!policy) {
    std::cerr << "pursuit launch: " << policy.error().message << " (see pursuit launch --help)\n";
    return kUsageError;
  }
  launch.restart = policy.value();
  return pursuit::cli::runLaunch(launch);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pursuit: a decentralized multi-agent pursuit-evasion middleware (YAMAM coalitions, Q-learning)"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.set_version_flag("--version",
                       std::string("pursuit ") + PURSUIT_VERSION + " (" + pursuit::dds::ddsVendor() + ")");
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  pursuit::cli::SimArgs sim;
  pursuit::cli::ReportOptions report;
  pursuit::cli::SolveOptions solve;
  pursuit::cli::WorldArgs world;
  pursuit::cli::AgentArgs agent;
  std::string restart = "no";  // launch --restart, parsed after the command line
  pursuit::cli::LaunchArgs launch;
  pursuit::cli::ViewArgs view;
  pursuit::cli::ReplayArgs replay;
  pursuit::cli::ViewArgs record;
  record.faceless = true;
  record.command = "record";
  CLI::App* sim_cmd = pursuit::cli::addSimCommand(app, sim);
  CLI::App* report_cmd = pursuit::cli::addReportCommand(app, report);
  CLI::App* solve_cmd = pursuit::cli::addSolveCommand(app, solve);
  CLI::App* world_cmd = pursuit::cli::addWorldCommand(app, world);
  CLI::App* agent_cmd = pursuit::cli::addAgentCommand(app, agent);
  CLI::App* launch_cmd = pursuit::cli::addLaunchCommand(app, launch, restart);
  CLI::App* view_cmd = pursuit::cli::addViewCommand(app, view);
  CLI::App* replay_cmd = pursuit::cli::addReplayCommand(app, replay);
  CLI::App* record_cmd = pursuit::cli::addRecordCommand(app, record);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "pursuit: " << e.what() << " (see pursuit --help)\n";
    return kUsageError;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("pursuit"));  // unbuffered, apart from the results
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%l] %v");
  if (*sim_cmd) return runSim(sim);
  if (*solve_cmd) return pursuit::cli::runSolveCommand(solve);
  if (*report_cmd) return pursuit::cli::runReportCommand(report);
  pursuit::cli::installStopHandlers();
  if (*world_cmd) return pursuit::cli::runWorld(world);
  if (*agent_cmd) return pursuit::cli::runAgent(agent);
  if (*view_cmd) return pursuit::cli::runView(view);
  if (*replay_cmd) return pursuit::cli::runReplay(replay);
  if (*record_cmd) return pursuit::cli::runView(record);
  if (*launch_cmd) return runLaunchCommand(launch, restart, log_level);
  return kUsageError;
}
