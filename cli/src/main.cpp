// The `pursuit` executable: subcommands glue the layers together (DESIGN §8).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "pursuit/cli/simulation.hpp"
#include "pursuit/cli/solve_command.hpp"
#include "pursuit/world/scenario.hpp"

namespace {

constexpr int kUsageError = 2;

struct SimArgs {
  std::string scenario;
  std::uint32_t episodes = 1;
  std::vector<std::string> coalitions;
  std::string planner;
  std::optional<std::uint64_t> seed;
  std::string spawn = "scenario";
  std::string out;
};

// Writes `text` to `path` through a temporary file and a rename, so that a failed run never leaves half a file.
bool writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!(out << text)) return false;
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  return !ec;
}

int runSim(const SimArgs& args) {
  auto loaded = pursuit::world::loadScenarioFile(args.scenario);
  if (!loaded) {
    std::cerr << "pursuit sim: " << loaded.error().message << "\n";
    return kUsageError;
  }
  pursuit::world::Scenario scenario = std::move(loaded).value();
  if (!args.planner.empty()) scenario.planner.kind = args.planner;
  std::vector<std::string> methods = args.coalitions;
  if (methods.empty()) methods.push_back(scenario.coalition.method);
  std::vector<pursuit::cli::RunResult> runs;
  for (const std::string& method : methods) {
    pursuit::cli::SimOptions options;
    options.coalition = method;
    options.episodes = args.episodes;
    options.seed = args.seed.value_or(scenario.seed);
    options.random_spawn = args.spawn == "random";
    std::filesystem::path dir;
    std::ofstream trace;
    if (!args.out.empty()) {
      dir = methods.size() == 1 ? std::filesystem::path(args.out) : std::filesystem::path(args.out) / method;
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) {
        std::cerr << "pursuit sim: --out '" << dir.string() << "': cannot create the folder: " << ec.message() << "\n";
        return kUsageError;
      }
      trace.open(dir / "trace.jsonl.tmp", std::ios::binary | std::ios::trunc);
      if (!trace) {
        std::cerr << "pursuit sim: cannot write '" << (dir / "trace.jsonl").string() << "'\n";
        return 1;
      }
    }
    spdlog::info("sim: {} episodes of '{}' with {} / {}, seed {}, spawn {}", options.episodes, scenario.name, method,
                 scenario.planner.kind, options.seed, args.spawn);
    runs.push_back(pursuit::cli::runSimulation(scenario, options, trace.is_open() ? &trace : nullptr));
    if (!args.out.empty()) {
      trace.close();
      std::error_code ec;
      std::filesystem::rename(dir / "trace.jsonl.tmp", dir / "trace.jsonl", ec);
      if (ec || !writeFileAtomically(dir / "results.json", pursuit::cli::toJson(runs.back()).dump(1) + "\n")) {
        std::cerr << "pursuit sim: cannot write the results in '" << dir.string() << "'\n";
        return 1;
      }
    }
  }
  std::cout << "Table 1 (" << scenario.name << ", " << scenario.planner.kind << ", spawn " << args.spawn << ", "
            << args.episodes << " episodes)\n"
            << pursuit::cli::formatTable1(runs);
  if (runs.size() == 2) {
    const double a = pursuit::cli::summarize(runs[0]).mean_capture_time;
    const double b = pursuit::cli::summarize(runs[1]).mean_capture_time;
    if (b > 0) std::cout << "capture-time ratio " << runs[0].coalition << "/" << runs[1].coalition << ": " << a / b << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pursuit: a decentralized multi-agent pursuit-evasion middleware (YAMAM coalitions, Q-learning)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pursuit ") + PURSUIT_VERSION);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  SimArgs sim;
  CLI::App* sim_cmd = app.add_subcommand("sim", "Run the world and every agent in this process");
  sim_cmd->add_option("--scenario", sim.scenario, "Scenario YAML file")->required();
  sim_cmd->add_option("--episodes", sim.episodes, "Number of episodes")->check(CLI::Range(1u, 1000000u));
  sim_cmd->add_option("--coalition", sim.coalitions,
                      "yamam or agr (default: the scenario's); 'yamam,agr' runs both with the same seeds")
      ->delimiter(',')
      ->check(CLI::IsMember({"yamam", "agr"}));
  sim_cmd->add_option("--planner", sim.planner, "qlearning, shortest or greedy (default: the scenario's)")
      ->check(CLI::IsMember({"qlearning", "shortest", "greedy"}));
  sim_cmd->add_option("--seed", sim.seed, "Run seed (default: the scenario's)");
  sim_cmd->add_option("--spawn", sim.spawn, "scenario: the fixed start cells; random: seeded random cells per episode")
      ->check(CLI::IsMember({"scenario", "random"}));
  sim_cmd->add_option("--out", sim.out, "Folder for results.json and trace.jsonl (one subfolder per method when several)");

  pursuit::cli::SolveOptions solve;
  CLI::App* solve_cmd = app.add_subcommand("solve", "Solve one coalition instance: JSON in, JSON out");
  solve_cmd->add_option("--solver", solve.solver, "exact, enumerate or agr")
      ->check(CLI::IsMember({"exact", "enumerate", "agr"}));
  solve_cmd->add_option("--input", solve.input, "Instance file, or - for standard input");
  solve_cmd->add_option("--repeat", solve.repeat, "Solve K times and report the mean time")->check(CLI::Range(1u, 100000000u));
  solve_cmd->add_option("--max-coalitions", solve.max_coalitions, "enumerate refuses instances with more coalitions")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "pursuit: " << e.what() << " (see pursuit --help)\n";
    return kUsageError;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%l] %v");
  if (*sim_cmd) return runSim(sim);
  if (*solve_cmd) return pursuit::cli::runSolveCommand(solve);
  return kUsageError;
}
