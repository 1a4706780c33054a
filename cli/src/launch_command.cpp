// `pursuit launch`: the world and one process per agent on this machine, their command lines built from
// launch's options and then supervised (supervisor.hpp). Exits 0 when the run completed (the world exited
// 0 and wrote results.json). Runs on the calling thread only.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/core/result.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/world/scenario.hpp"
#include "supervisor.hpp"

namespace pursuit::cli {
namespace {

// `--agent-exe [odd=|even=|ID,ID,...=]PATH`: which executable runs agent `id`.
std::string exeFor(std::uint32_t id, const LaunchArgs& args) {
  std::string exe = args.self;
  for (const std::string& spec : args.agent_exes) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) {
      exe = spec;
      continue;
    }
    const std::string selector = spec.substr(0, eq), path = spec.substr(eq + 1);
    bool match = (selector == "odd" && id % 2 == 1) || (selector == "even" && id % 2 == 0);
    std::stringstream ids(selector);
    for (std::string item; std::getline(ids, item, ',');)
      if (!item.empty() && item.find_first_not_of("0123456789") == std::string::npos &&
          std::stoul(item) == id)
        match = true;
    if (match) exe = path;
  }
  return exe;
}

// The DDS vendor `exe` is built on ("fastdds", "cyclonedds"), from its --version; empty when unknown.
std::string vendorOf(const std::string& exe) {
  const std::string command = "'" + exe + "' --version 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "";
  char line[256] = {};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  pclose(pipe);
  return read ? dds::vendorFamily(line) : "";
}

// A secure launch whose agents run another vendor's build is refused before anything starts: the two
// vendors' PKI-DH handshakes do not complete with each other (docs/security.md). Success when it may run.
Status mixedSecureVendors(const LaunchArgs& args) {
  const std::string own = dds::vendorFamily(dds::ddsVendor());
  for (const std::string& spec : args.agent_exes) {
    const std::string path = spec.substr(spec.find('=') == std::string::npos ? 0 : spec.find('=') + 1);
    const std::string other = vendorOf(path);
    if (other == own) continue;
    return Error{
        "--secure with --agent-exe '" + spec + "': " + path + " is built on " +
        (other.empty() ? std::string("an unknown DDS vendor (its --version names none)") : other) +
        ", this launch on " + own +
        ": a secure run cannot mix DDS vendors, because Fast DDS 2.9 and Cyclone DDS 0.10 encode the "
        "Diffie-Hellman public key of the PKI-DH handshake differently, so their participants never "
        "authenticate each other (docs/security.md); run every process on one vendor, or drop --secure"};
  }
  return {};
}

// The world's command line: the launch's options that concern it, then `common`.
std::vector<std::string> worldArgv(const LaunchArgs& args, const world::Scenario& scenario,
                                   const std::string& out, const std::vector<std::string>& common) {
  std::vector<std::string> argv = {args.self,      "--log-level",
                                   args.log_level, "world",
                                   "--scenario",   args.scenario,
                                   "--episodes",   std::to_string(args.episodes),
                                   "--domain",     std::to_string(args.domain),
                                   "--out",        out,
                                   "--spawn",      args.spawn};
  argv.insert(argv.end(), common.begin(), common.end());
  if (args.startup_ms != kDefaultStartupMs)
    argv.insert(argv.end(), {"--startup-ms", std::to_string(args.startup_ms)});
  if (args.min_tick_ms != 0) argv.insert(argv.end(), {"--min-tick-ms", std::to_string(args.min_tick_ms)});
  if (args.observers != 0) argv.insert(argv.end(), {"--observers", std::to_string(args.observers)});
  if (!args.coalition.empty()) argv.insert(argv.end(), {"--coalition", args.coalition});
  if (args.quiet) argv.push_back("--quiet");
  const std::string method = args.coalition.empty() ? scenario.coalition.method : args.coalition;
  argv.insert(argv.end(),
              {"--planner", plannerFor(method, scenario.planner.kind, args.planner, args.agr_planner)});
  return argv;
}

// Agent `id`'s command line, the same at every (re)start.
std::vector<std::string> agentArgv(const LaunchArgs& args, std::uint32_t id, const char* role,
                                   const std::vector<std::string>& common) {
  std::vector<std::string> argv = {exeFor(id, args), "--log-level",      args.log_level,
                                   "agent",          "--role",           role,
                                   "--id",           std::to_string(id), "--scenario",
                                   args.scenario,    "--domain",         std::to_string(args.domain)};
  argv.insert(argv.end(), common.begin(), common.end());
  argv.insert(argv.end(), {"--heartbeat-ms", std::to_string(args.liveness.heartbeat_ms)});
  if (args.world_timeout_ms != kDefaultWorldTimeoutMs)  // only when set: an --agent-exe may predate it
    argv.insert(argv.end(), {"--world-timeout-ms", std::to_string(args.world_timeout_ms)});
  if (args.startup_ms != kDefaultStartupMs)
    argv.insert(argv.end(), {"--startup-ms", std::to_string(args.startup_ms)});
  if (!args.coalition.empty()) argv.insert(argv.end(), {"--coalition", args.coalition});
  return argv;
}

// Every identity of a secure run checked before any child starts; false after saying what is wrong.
bool securityUsable(const LaunchArgs& args, const world::Scenario& scenario) {
  if (auto vendors = mixedSecureVendors(args); !vendors) {
    std::cerr << "pursuit launch: " << vendors.error().message << "\n";
    return false;
  }
  if (!securityOrSay(args.secure, "world", "launch")) return false;
  std::vector<std::uint32_t> ids;
  for (const auto& p : scenario.pursuers) ids.push_back(p.id);
  for (const auto& e : scenario.evaders) ids.push_back(e.id);
  for (std::uint32_t id : ids)
    if (!securityOrSay(args.secure, "agent-" + std::to_string(id), "launch")) return false;
  return true;
}

}  // namespace

int runLaunch(const LaunchArgs& args) {
  auto loaded = world::loadScenarioFile(args.scenario);
  if (!loaded) {
    std::cerr << "pursuit launch: " << loaded.error().message << "\n";
    return kUsageError;
  }
  const world::Scenario& scenario = loaded.value();
  for (const std::string& spec : args.agent_exes) {
    const std::string path = spec.substr(spec.find('=') == std::string::npos ? 0 : spec.find('=') + 1);
    if (access(path.c_str(), X_OK) != 0) {
      std::cerr << "pursuit launch: --agent-exe '" << spec << "': " << path << " is not an executable\n";
      return kUsageError;
    }
  }
  const std::string out = args.out.empty() ? "out/launch" : args.out;
  if (auto liveness = checkLiveness(args.liveness); !liveness) {
    std::cerr << "pursuit launch: " << liveness.error().message << "\n";
    return kUsageError;
  }
  if (!resolveNetworkOrSay(args.network, "launch")) return kUsageError;
  if (!args.secure.empty() && !securityUsable(args, scenario)) return kUsageError;
  std::vector<std::string> common = {"--lease-ms", std::to_string(args.liveness.lease_ms)};
  if (!args.secure.empty()) common.insert(common.end(), {"--secure", args.secure});
  const auto network = args.network.arguments();
  common.insert(common.end(), network.begin(), network.end());
  if (args.seed) common.insert(common.end(), {"--seed", std::to_string(*args.seed)});

  std::vector<ChildCommand> children = {{"world", worldArgv(args, scenario, out, common)}};
  auto agent = [&](std::uint32_t id, const char* role) {
    std::vector<std::string> argv = agentArgv(args, id, role, common);
    std::string name = std::string(role) + " " + std::to_string(id);
    if (argv.front() != args.self) name += " (" + argv.front() + ")";
    children.push_back({std::move(name), std::move(argv)});
  };
  for (const auto& p : scenario.pursuers) agent(p.id, "pursuer");
  for (const auto& e : scenario.evaders) agent(e.id, "evader");

  const bool completed = supervise(args, children);
  if (stopRequested()) return 130;
  if (!completed) return 1;
  if (!std::ifstream(out + "/results.json")) {
    std::cerr << "launch: the world exited 0 but wrote no " << out << "/results.json\n";
    return 1;
  }
  return 0;
}

}  // namespace pursuit::cli
