// Coalition formation (DESIGN §4): one instance, the selection of evaders, the integer score that every
// machine compares the same way, and the solvers behind one interface. Pure; any thread.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/coordinator/skills.hpp"
#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::coordinator {

struct PursuerInput {
  std::uint32_t id = 0;
  Cell pos;
  std::uint32_t tasks_achieved = 0;  // ts
  std::uint32_t tasks_affected = 0;  // ta
};

struct EvaderInput {
  std::uint32_t id = 0;
  Cell pos;
  std::uint32_t required = 4;  // Ψ
};

using protocol::TyingEntry;  // Tying(G, j), as the adverts carry it

struct CoalitionProblem {
  int width = 80;
  int height = 80;
  SkillWeights weights;
  std::vector<PursuerInput> pursuers;
  std::vector<EvaderInput> evaders;
  std::vector<TyingEntry> tying;
};

struct Group {
  std::uint32_t evader = 0;
  std::vector<std::uint32_t> pursuers;  // sorted ascending
  friend bool operator==(const Group&, const Group&) = default;
};

struct Coalition {
  std::vector<Group> groups;  // ascending evader id
  double tsd = 0;             // TSD(coalition): the mean of the groups' TSD
  std::int64_t score = 0;     // the integer that is compared (DESIGN §4)
};

struct Solution {
  Coalition coalition;
  CoalitionCount coalitions;  // eq. (4) for the selected evaders
  std::uint64_t visited = 0;  // coalitions actually scored
};

// Refuses what DESIGN §4 and the `solve` contract call invalid: duplicate ids, ts > ta, positions off
// the grid, tying groups of the wrong size, unknown ids, values outside [0, 1], ... The error names the
// field.
Status validateProblem(const CoalitionProblem& problem);

// Selected evaders, in ascending evader id: an evader whose Ψ no longer fits in the pursuers left is skipped.
std::vector<EvaderInput> selectEvaders(const CoalitionProblem& problem);

// TSD(coalition) in floating point and its integer score, for groups of selected evaders.
double coalitionTaskSkillDegree(const CoalitionProblem& problem, const std::vector<Group>& groups);
std::int64_t coalitionScore(const CoalitionProblem& problem, const std::vector<Group>& groups);

class CoalitionSolver {
 public:
  virtual ~CoalitionSolver() = default;
  virtual std::string_view name() const = 0;
  // `problem` must be valid (validateProblem). Tying entries whose members are not all present are ignored.
  virtual Solution solve(const CoalitionProblem& problem) const = 0;
};

// "enumerate" (Algorithm 1), "exact" (assignment + tied groups) or "agr" (the baseline); nullptr otherwise.
std::unique_ptr<CoalitionSolver> makeCoalitionSolver(std::string_view name);

}  // namespace pursuit::coordinator
