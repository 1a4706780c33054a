// The skills of YAMAM (DESIGN §4): Ω, Dist, Tying and the Task Skill Degree, one function per equation of
// the paper. Pure functions; any thread.
#pragma once

#include <cstdint>
#include <span>

#include "pursuit/world/grid.hpp"

namespace pursuit::coordinator {

using world::Cell;

struct SkillWeights {
  double omega = 1.0;  // η1
  double dist = 1.0;   // η2
  double tying = 1.0;  // η3
  double sum() const { return omega + dist + tying; }
};

// ω_i = max(0.1, ts/ta), and 0.1 when ta = 0.
double pursuerProcessingDegree(std::uint64_t tasks_achieved, std::uint64_t tasks_affected);
// Ω(G) = mean of the members' ω_i.
double taskProcessingDegree(std::span<const double> member_degrees);  // eq. (1)
// Dist(G, j) = mean Euclidean distance from the members to the evader.
double averageGoalDistance(std::span<const Cell> members, Cell evader);  // eq. (2)
// DistScore = 1 − Dist / D_max: rewards closeness (DESIGN §4).
double goalDistanceScore(double average_distance, double max_distance);
// Tying after the group captured the evader once more.
double updatedTaskAcquaintance(double tying, double y1, double y2);  // eq. (3)
// TSD(G, j) = (η1·Ω + η2·DistScore + η3·Tying) / (η1 + η2 + η3).
double taskSkillDegree(double omega, double distance_score, double tying, const SkillWeights& w);  // eq. (5)

// The number of coalitions for `pursuers` pursuers and the selected evaders' Ψ values.
struct CoalitionCount {
  double value = 0;         // may be +inf when beyond double range
  double log10 = 0;         // log10(value), always finite
  bool fits_uint64 = true;  // value is exact in `exact`
  std::uint64_t exact = 0;
};
CoalitionCount coalitionCount(std::uint64_t pursuers, std::span<const std::uint32_t> required);  // eq. (4)

// Scores are compared as integers: a term in units of 1e-9, rounded (DESIGN §4).
std::int64_t toScoreUnits(double term);

}  // namespace pursuit::coordinator
