#include "pursuit/dds/validate.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "pursuit/dds/bus.hpp"

namespace pursuit::dds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend carries

std::string Sender::text() const {
  std::string out;
  char byte[4];
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    std::snprintf(byte, sizeof byte, i ? ".%02x" : "%02x", prefix[i]);
    out += byte;
  }
  return out;
}

namespace {

using Why = Status;  // success, or the first reason a sample is refused

Why overBound(const char* field, std::size_t size, std::size_t bound) {
  if (size <= bound) return {};
  return Error{std::string(field) + " has " + std::to_string(size) + " elements, over its bound of " +
               std::to_string(bound)};
}

Why notFinite(const char* field, double v) {
  if (std::isfinite(v)) return {};
  return Error{std::string(field) + " is not a finite number"};
}

Why outside(const char* field, double v, double lo, double hi) {
  if (auto w = notFinite(field, v); !w) return w;
  if (v >= lo && v <= hi) return {};
  return Error{std::string(field) + " " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]"};
}

Why flag(const char* field, std::uint8_t v) {
  if (v <= 1) return {};
  return Error{std::string(field) + " " + std::to_string(v) + " is neither 0 nor 1"};
}

Why role(const char* field, std::uint8_t v) {
  if (v <= 1) return {};
  return Error{std::string(field) + " " + std::to_string(v) + " is not a role (0 pursuer, 1 evader)"};
}

// The first reason of several checks.
template <typename... W>
Why first(W&&... whys) {
  Why out;
  ((out = out ? std::forward<W>(whys) : out), ...);
  return out;
}

// A map of at least one cell, within the wire's bounds (map_cells.hpp).
Why mapSize(const GridMapMsg& m) {
  const std::string grid = std::to_string(m.width) + "x" + std::to_string(m.height);
  if (m.width == 0 || m.height == 0) return Error{"GridMap is " + grid};
  if (m.width > bounds::kMapSide || m.height > bounds::kMapSide)
    return Error{"GridMap is " + grid + ": a side over " + std::to_string(bounds::kMapSide) +
                 " (positions are int16)"};
  const std::size_t n = static_cast<std::size_t>(m.width) * m.height;
  if (n > bounds::kMapCells)
    return Error{"GridMap is " + grid + ": " + std::to_string(n) + " cells, over the bound of " +
                 std::to_string(bounds::kMapCells)};
  return {};
}

Why check(const GridMapMsg& m) {
  if (!m.cells_fault.empty()) return Error{m.cells_fault};
  if (auto w = mapSize(m); !w) return w;
  if (auto w = first(overBound("GridMap.cells", m.cells.size(), bounds::kCells),
                     overBound("GridMap.scenario", m.scenario.size(), bounds::kScenarioName),
                     overBound("GridMap.coalition", m.coalition.size(), bounds::kConfigName),
                     overBound("GridMap.planner", m.planner.size(), bounds::kConfigName),
                     overBound("GridMap.scenario_text", m.scenario_text.size(), bounds::kScenarioText));
      !w)
    return w;
  if (m.cells.size() != static_cast<std::size_t>(m.width) * m.height)
    return Error{"GridMap.cells has " + std::to_string(m.cells.size()) + " cells for a " +
                 std::to_string(m.width) + "x" + std::to_string(m.height) + " grid"};
  for (std::uint8_t c : m.cells)
    if (c > 1) return Error{"GridMap.cells holds " + std::to_string(c) + " (0 free, 1 obstacle)"};
  if (m.coalition != "yamam" && m.coalition != "agr")
    return Error{"GridMap.coalition '" + m.coalition + "' is not yamam or agr"};
  if (m.planner != "qlearning" && m.planner != "shortest" && m.planner != "greedy")
    return Error{"GridMap.planner '" + m.planner + "' is not qlearning, shortest or greedy"};
  return {};
}

Why check(const WorldStateMsg& m) {
  if (auto w = first(overBound("WorldState.agents", m.agents.size(), bounds::kAgentIds),
                     overBound("WorldState.captured", m.captured.size(), bounds::kAgentIds),
                     overBound("WorldState.refused", m.refused.size(), bounds::kAgentIds));
      !w)
    return w;
  if (!knownPhase(m.phase))
    return Error{"WorldState.phase " + std::to_string(static_cast<int>(m.phase)) + " is not a phase"};
  if (auto w = outside("WorldState.omega", m.omega, 0.0, 1.0); !w) return w;
  for (const auto& a : m.agents) {
    if (auto w = role("WorldState.agents.role", a.role); !w) return w;
    if (a.group < -1) return Error{"WorldState.agents.group " + std::to_string(a.group) + " is below -1"};
  }
  return {};
}

Why check(const MoveIntentMsg& m) {
  if (m.action > 4) return Error{"MoveIntent.action " + std::to_string(m.action) + " is not a move (0-4)"};
  if (m.group < -1) return Error{"MoveIntent.group " + std::to_string(m.group) + " is below -1"};
  return first(flag("MoveIntent.played", m.played), outside("MoveIntent.omega", m.omega, 0.0, 1.0),
               notFinite("MoveIntent.reward", m.reward));
}

Why check(const SkillAdvertMsg& m) {
  if (auto w = first(overBound("SkillAdvert.distances", m.distances.size(), bounds::kDistances),
                     overBound("SkillAdvert.tying", m.tying.size(), bounds::kTyingEntries),
                     overBound("SkillAdvert.vote_view", m.vote_view.size(), bounds::kAgentIds),
                     outside("SkillAdvert.omega", m.omega, 0.0, 1.0));
      !w)
    return w;
  for (const auto& d : m.distances)
    if (auto w = outside("SkillAdvert.distances.distance", d.distance, 0.0, 1e9); !w) return w;
  for (const auto& t : m.tying)
    if (auto w = first(overBound("SkillAdvert.tying.pursuers", t.pursuers.size(), bounds::kMembers),
                       notFinite("SkillAdvert.tying.value", t.value));
        !w)
      return w;
  if (m.vote_round < -1)
    return Error{"SkillAdvert.vote_round " + std::to_string(m.vote_round) + " is below -1"};
  return {};
}

Why check(const RoleProposalMsg& m) {
  if (auto w = overBound("RoleProposal.members", m.members.size(), bounds::kMembers); !w) return w;
  if (m.evader < -1) return Error{"RoleProposal.evader " + std::to_string(m.evader) + " is below -1"};
  return {};
}

Why check(const RoleCommitMsg& m) {
  return first(overBound("RoleCommit.view", m.view.size(), bounds::kAgentIds),
               notFinite("RoleCommit.tsd", m.tsd));
}

Why check(const AgentStatusMsg& m) {
  if (auto w = first(overBound("AgentStatus.vendor", m.vendor.size(), bounds::kVendorName),
                     overBound("AgentStatus.heard", m.heard.size(), bounds::kAgentIds),
                     role("AgentStatus.role", m.role), flag("AgentStatus.committed", m.committed));
      !w)
    return w;
  if (!knownStage(static_cast<std::uint8_t>(m.stage)))
    return Error{"AgentStatus.stage " + std::to_string(static_cast<int>(m.stage)) + " is not a stage"};
  return {};
}

}  // namespace

Status wellFormed(const Message& m) {
  return std::visit([](const auto& x) { return check(x); }, m);
}

}  // namespace pursuit::dds
