#include "pursuit/world/scenario_description.hpp"

#include <charconv>
#include <cstdio>
#include <map>
#include <sstream>

#include "pursuit/core/fnv1a.hpp"
#include "pursuit/core/hex.hpp"

namespace pursuit::world {
namespace {

std::uint64_t fnv1a(const std::string& bytes) { return Fnv1a().bytes(bytes).value(); }

std::string exact(double v) {  // the shortest text that reads back as the same double
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

// "key: value" → key (the part before the first ": ").
std::map<std::string, std::string> byKey(const std::vector<std::string>& lines) {
  std::map<std::string, std::string> m;
  for (const std::string& line : lines) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos)
      m[line] = "";
    else
      m[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return m;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

std::vector<std::string> describeScenario(const Scenario& s) {
  std::vector<std::string> out;
  int obstacles = 0;
  for (auto c : s.grid.cells()) obstacles += c != 0;
  out.push_back("grid: " + std::to_string(s.grid.width()) + "x" + std::to_string(s.grid.height()));
  out.push_back("grid.obstacles: " + std::to_string(obstacles));
  out.push_back("grid.cells: " + hex16(fnv1a(std::string(s.grid.cells().begin(), s.grid.cells().end()))));
  for (const auto& p : s.pursuers)
    out.push_back("pursuer " + std::to_string(p.id) + ": " + std::to_string(p.start.x) + "," +
                  std::to_string(p.start.y));
  for (const auto& e : s.evaders)
    out.push_back("evader " + std::to_string(e.id) + ": " + std::to_string(e.start.x) + "," +
                  std::to_string(e.start.y) + " required " + std::to_string(e.required) + " policy " +
                  formatEvaderPolicy(e.policy));
  const auto& c = s.coalition;
  out.push_back("coalition.solver: " + c.solver);
  out.push_back("coalition.weights: " + exact(c.weight_omega) + "," + exact(c.weight_dist) + "," +
                exact(c.weight_tying));
  out.push_back("coalition.tying: " + exact(c.tying_step) + "," + exact(c.tying_first));
  const auto& p = s.planner;
  out.push_back("planner.alpha: " + exact(p.alpha));
  out.push_back("planner.gamma: " + exact(p.gamma));
  out.push_back("planner.epsilon: " + exact(p.epsilon_start) + "," + exact(p.epsilon_end) + "," +
                exact(p.epsilon_decay));
  out.push_back("planner.initial_q: " + exact(p.initial_q));
  out.push_back("planner.start: " + p.start);
  out.push_back("planner.experience: " + p.experience);
  out.push_back("planner.rewards: " + exact(p.reward_tick) + "," + exact(p.reward_refused) + "," +
                exact(p.reward_capture));
  out.push_back("episodes.max_ticks: " + std::to_string(s.episodes.max_ticks));
  out.push_back("episodes.life: " + std::to_string(s.episodes.life));
  return out;
}

std::string scenarioText(const Scenario& scenario) {
  std::string text;
  for (const std::string& line : describeScenario(scenario)) text += line + "\n";
  return text;
}

std::uint64_t scenarioDigest(const std::string& text) { return fnv1a(text); }
std::uint64_t scenarioDigest(const Scenario& scenario) { return fnv1a(scenarioText(scenario)); }

std::vector<std::string> scenarioDifferences(const Scenario& ours, const std::string& theirs,
                                             const std::string& their_name, std::size_t limit) {
  const auto a = byKey(describeScenario(ours));
  const auto b = byKey(splitLines(theirs));
  std::vector<std::string> all;
  for (const auto& [key, value] : a) {
    auto it = b.find(key);
    if (it == b.end())
      all.push_back(key + ": " + value + " here, absent from " + their_name);
    else if (it->second != value)
      all.push_back(key + ": " + value + " here, " + it->second + " in " + their_name);
  }
  for (const auto& [key, value] : b)
    if (!a.count(key)) all.push_back(key + ": absent here, " + value + " in " + their_name);
  if (all.size() > limit) {
    const std::size_t more = all.size() - limit;
    all.resize(limit);
    all.push_back("... and " + std::to_string(more) + " more");
  }
  return all;
}

}  // namespace pursuit::world
