// `pursuit launch`: the world and one process per agent on this machine; progress, Table 1, and every
// child stopped on exit or Ctrl-C. Exits non-zero when any child failed.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <thread>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::cli {
namespace {

struct Child {
  pid_t pid = -1;
  std::string what;
  int status = -1;  // exit code once it ended
};

pid_t spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(args[0], args.data());
    std::cerr << "pursuit launch: cannot run " << argv[0] << ": " << std::strerror(errno) << "\n";
    _exit(127);
  }
  return pid;
}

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
      if (!item.empty() && item.find_first_not_of("0123456789") == std::string::npos && std::stoul(item) == id) match = true;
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
// vendors' PKI-DH handshakes do not complete with each other (docs/security.md). Nullopt when it may run.
std::optional<std::string> mixedSecureVendors(const LaunchArgs& args) {
  const std::string own = dds::vendorFamily(dds::ddsVendor());
  for (const std::string& spec : args.agent_exes) {
    const std::string path = spec.substr(spec.find('=') == std::string::npos ? 0 : spec.find('=') + 1);
    const std::string other = vendorOf(path);
    if (other == own) continue;
    return "--secure with --agent-exe '" + spec + "': " + path + " is built on " +
           (other.empty() ? std::string("an unknown DDS vendor (its --version names none)") : other) +
           ", this launch on " + own +
           ": a secure run cannot mix DDS vendors, because Fast DDS 2.9 and Cyclone DDS 0.10 encode the "
           "Diffie-Hellman public key of the PKI-DH handshake differently, so their participants never "
           "authenticate each other (docs/security.md); run every process on one vendor, or drop --secure";
  }
  return std::nullopt;
}

constexpr auto kStopGrace = std::chrono::seconds(5);  // from SIGTERM to SIGKILL

}  // namespace

int runLaunch(const LaunchArgs& args) {
  auto loaded = world::loadScenarioFile(args.scenario);
  if (!loaded) {
    std::cerr << "pursuit launch: " << loaded.error().message << "\n";
    return 2;
  }
  const world::Scenario& scenario = loaded.value();
  for (const std::string& spec : args.agent_exes) {
    const std::string path = spec.substr(spec.find('=') == std::string::npos ? 0 : spec.find('=') + 1);
    if (access(path.c_str(), X_OK) != 0) {
      std::cerr << "pursuit launch: --agent-exe '" << spec << "': " << path << " is not an executable\n";
      return 2;
    }
  }
  const std::string out = args.out.empty() ? "out/launch" : args.out;
  const std::string domain = std::to_string(args.domain);
  if (auto error = checkLiveness(args.liveness)) {
    std::cerr << "pursuit launch: " << *error << "\n";
    return 2;
  }
  if (!resolveNetworkOrSay(args.network, "launch")) return 2;
  if (!args.secure.empty()) {  // every identity of the run checked here, before any child starts
    if (auto mixed = mixedSecureVendors(args)) {
      std::cerr << "pursuit launch: " << *mixed << "\n";
      return 2;
    }
    if (!securityOrSay(args.secure, "world", "launch")) return 2;
    std::vector<std::uint32_t> ids;
    for (const auto& p : scenario.pursuers) ids.push_back(p.id);
    for (const auto& e : scenario.evaders) ids.push_back(e.id);
    for (std::uint32_t id : ids)
      if (!securityOrSay(args.secure, "agent-" + std::to_string(id), "launch")) return 2;
  }
  std::vector<std::string> common_run = {"--lease-ms", std::to_string(args.liveness.lease_ms)};
  if (!args.secure.empty()) common_run.insert(common_run.end(), {"--secure", args.secure});
  const auto network = args.network.arguments();
  common_run.insert(common_run.end(), network.begin(), network.end());
  if (args.seed) common_run.insert(common_run.end(), {"--seed", std::to_string(*args.seed)});
  std::vector<Child> children;
  std::vector<std::string> world_argv = {args.self,      "--log-level", args.log_level, "world", "--scenario",
                                         args.scenario,  "--episodes",  std::to_string(args.episodes),
                                         "--domain",     domain,        "--out",        out,     "--spawn",
                                         args.spawn};
  world_argv.insert(world_argv.end(), common_run.begin(), common_run.end());
  if (args.startup_ms != kDefaultStartupMs)
    world_argv.insert(world_argv.end(), {"--startup-ms", std::to_string(args.startup_ms)});
  if (!args.coalition.empty()) world_argv.insert(world_argv.end(), {"--coalition", args.coalition});
  if (args.quiet) world_argv.push_back("--quiet");
  const std::string method = args.coalition.empty() ? scenario.coalition.method : args.coalition;
  world_argv.insert(world_argv.end(),
                    {"--planner", plannerFor(method, scenario.planner.kind, args.planner, args.agr_planner)});
  children.push_back({spawn(world_argv), "world"});
  auto agent = [&](std::uint32_t id, const char* role) {
    std::vector<std::string> argv = {exeFor(id, args), "--log-level", args.log_level, "agent", "--role", role,
                                     "--id", std::to_string(id), "--scenario", args.scenario, "--domain", domain};
    argv.insert(argv.end(), common_run.begin(), common_run.end());
    argv.insert(argv.end(), {"--heartbeat-ms", std::to_string(args.liveness.heartbeat_ms)});
    if (args.world_timeout_ms != kDefaultWorldTimeoutMs)  // only when set: an --agent-exe may predate it
      argv.insert(argv.end(), {"--world-timeout-ms", std::to_string(args.world_timeout_ms)});
    if (args.startup_ms != kDefaultStartupMs)
      argv.insert(argv.end(), {"--startup-ms", std::to_string(args.startup_ms)});
    if (!args.coalition.empty()) argv.insert(argv.end(), {"--coalition", args.coalition});
    children.push_back({spawn(argv), std::string(role) + " " + std::to_string(id) + " (" + argv[0] + ")"});
  };
  for (const auto& p : scenario.pursuers) agent(p.id, "pursuer");
  for (const auto& e : scenario.evaders) agent(e.id, "evader");
  if (!args.quiet)
    std::cerr << "launch: world and " << children.size() - 1 << " agents started on domain " << args.domain << "\n";

  const auto start = std::chrono::steady_clock::now();
  std::size_t running = children.size();
  bool failed = false, stopping = false, killed = false;
  std::optional<std::chrono::steady_clock::time_point> world_ended, stop_began;
  while (running > 0) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      for (Child& c : children)
        if (c.pid == pid) {
          c.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
          --running;
          if (c.status != 0 && !stopping) {
            std::cerr << "launch: " << c.what << " exited with " << c.status << "\n";
            failed = true;
          }
          if (c.what == "world") world_ended = std::chrono::steady_clock::now();
        }
      continue;
    }
    const auto now = std::chrono::steady_clock::now();
    const bool timed_out = args.timeout_s > 0 && now - start > std::chrono::seconds(args.timeout_s);
    // Agents end by themselves once the world announced the end; those still there 10 s later are stopped.
    if (world_ended && now - *world_ended > std::chrono::seconds(10) && !stopping) {
      std::cerr << "launch: agents still running 10 s after the world ended; stopping them\n";
      failed = true;
    }
    if ((stopRequested() || timed_out || failed) && !stopping) {
      if (timed_out) std::cerr << "launch: --timeout " << args.timeout_s << " s reached\n";
      failed = failed || timed_out;
      stopping = true;
      stop_began = now;
      for (const Child& c : children)
        if (c.status < 0) kill(c.pid, SIGTERM);
    }
    // A child that does not end within the grace period after SIGTERM (stuck inside a DDS call, say) is
    // killed, so that launch never outlives its --timeout by more than that.
    if (stop_began && !killed && now - *stop_began > kStopGrace) {
      killed = true;
      for (const Child& c : children)
        if (c.status < 0) {
          std::cerr << "launch: " << c.what << " still running " << kStopGrace.count()
                    << " s after SIGTERM; killed\n";
          kill(c.pid, SIGKILL);
        }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (stopRequested()) return 130;
  std::ifstream results(out + "/results.json");
  if (!results) {
    std::cerr << "launch: the world wrote no " << out << "/results.json\n";
    return 1;
  }
  return failed ? 1 : 0;
}

}  // namespace pursuit::cli
