// What the process commands share (process_commands.hpp, command_support.hpp): the stop signals, the
// network and security options resolved with their errors said, the liveness check. Main thread.
#include "pursuit/cli/process_commands.hpp"

#include <csignal>
#include <iostream>

#include "command_support.hpp"

namespace pursuit::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

}  // namespace

std::optional<world::Scenario> scenarioOrSay(const std::string& path, const char* command) {
  auto s = world::loadScenarioFile(path);
  if (!s) {
    std::cerr << "pursuit " << command << ": " << s.error().message << "\n";
    return std::nullopt;
  }
  return std::move(s).value();
}

std::string secondsText(std::uint32_t ms) {
  std::string text = std::to_string(ms / 1000);
  if (ms % 1000 != 0) {
    std::string fraction = std::to_string(1000 + ms % 1000).substr(1);
    while (fraction.back() == '0') fraction.pop_back();
    text += "." + fraction;
  }
  return text + " s";
}

std::optional<dds::NetworkConfig> resolveNetworkOrSay(const dds::NetworkOptions& options,
                                                      const char* command) {
  auto resolved = dds::resolveNetwork(options);
  if (!resolved) {
    std::cerr << "pursuit " << command << ": " << resolved.error().message << "\n";
    return std::nullopt;
  }
  return resolved.value();
}

std::optional<dds::SecurityFiles> securityOrSay(const std::string& dir, const std::string& identity,
                                                const char* command) {
  if (dir.empty()) return dds::SecurityFiles{};
  auto files = dds::resolveSecurity(dir, identity);
  if (!files) {
    std::cerr << "pursuit " << command << ": " << files.error().message << "\n";
    return std::nullopt;
  }
  return files.value();
}

Status checkLiveness(const Liveness& l) {
  if (l.lease_ms <= l.heartbeat_ms)
    return Error{"--lease-ms " + std::to_string(l.lease_ms) + " must be longer than --heartbeat-ms " +
                 std::to_string(l.heartbeat_ms) + " (every peer would be lost between two heartbeats)"};
  return {};
}

bool stopRequested() { return g_stop != 0; }
std::string plannerFor(const std::string& method, const std::string& scenario_planner,
                       const std::string& planner, const std::string& agr_planner) {
  if (!planner.empty()) return planner;
  if (method == "agr") return agr_planner.empty() ? "shortest" : agr_planner;
  return scenario_planner;
}

void installStopHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

}  // namespace pursuit::cli
