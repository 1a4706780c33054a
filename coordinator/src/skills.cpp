#include "pursuit/coordinator/skills.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pursuit::coordinator {

double pursuerProcessingDegree(std::uint64_t tasks_achieved, std::uint64_t tasks_affected) {
  if (tasks_affected == 0) return 0.1;
  return std::max(0.1, static_cast<double>(tasks_achieved) / static_cast<double>(tasks_affected));
}

double taskProcessingDegree(std::span<const double> member_degrees) {  // eq. (1)
  if (member_degrees.empty()) return 0.0;
  double sum = 0;
  for (double omega : member_degrees) sum += omega;
  return sum / static_cast<double>(member_degrees.size());
}

double averageGoalDistance(std::span<const Cell> members, Cell evader) {  // eq. (2)
  if (members.empty()) return 0.0;
  double sum = 0;
  for (Cell m : members) sum += world::euclideanDistance(m, evader);
  return sum / static_cast<double>(members.size());
}

double goalDistanceScore(double average_distance, double max_distance) {
  return max_distance > 0 ? 1.0 - average_distance / max_distance : 1.0;
}

double updatedTaskAcquaintance(double tying, double y1, double y2) {  // eq. (3)
  return tying == 0.0 ? y2 : std::min(tying + y1, 1.0);
}

double taskSkillDegree(double omega, double distance_score, double tying, const SkillWeights& w) {  // eq. (5)
  return (w.omega * omega + w.dist * distance_score + w.tying * tying) / w.sum();
}

CoalitionCount coalitionCount(std::uint64_t pursuers, std::span<const std::uint32_t> required) {  // eq. (4)
  // Π_j C(y − Σ_{k<j} Ψ_k, Ψ_j), multiplied exactly while it fits in 64 bits, in logarithms always.
  CoalitionCount count;
  count.exact = 1;
  double log10_sum = 0;
  std::uint64_t left = pursuers;
  for (std::uint32_t psi : required) {
    if (psi > left) return CoalitionCount{0, -std::numeric_limits<double>::infinity(), true, 0};
    for (std::uint32_t k = 1; k <= psi; ++k) {  // C(left, psi) = Π (left − psi + k) / k, exact per step
      const std::uint64_t factor = left - psi + k;
      if (count.fits_uint64) {
        std::uint64_t product = 0;
        if (__builtin_mul_overflow(count.exact, factor, &product))
          count.fits_uint64 = false;
        else
          count.exact = product / k;
      }
      log10_sum += std::log10(static_cast<double>(factor)) - std::log10(static_cast<double>(k));
    }
    left -= psi;
  }
  count.log10 = log10_sum;
  count.value = count.fits_uint64 ? static_cast<double>(count.exact) : std::pow(10.0, log10_sum);
  if (!count.fits_uint64) count.exact = 0;
  return count;
}

std::int64_t toScoreUnits(double term) { return std::llround(term * 1e9); }

}  // namespace pursuit::coordinator
