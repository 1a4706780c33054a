// libFuzzer target: the `pursuit solve` instance parser (cli::parseCoalitionProblem) on arbitrary bytes. A
// bad instance must come back as an Error; a good one must pass validateProblem and, when small, be solved by
// the exact solver and Algorithm 1 to the same score (the contract of coordinator/coalition.hpp).
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <string>

#include "pursuit/cli/solve_command.hpp"
#include "pursuit/coordinator/coalition.hpp"

namespace {
// Algorithm 1 visits every coalition: keep the instances it solves small, so that one input stays fast.
constexpr std::size_t kMaxPursuersToSolve = 6;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace c = pursuit::coordinator;
  const auto problem =
      pursuit::cli::parseCoalitionProblem(std::string(reinterpret_cast<const char*>(data), size));
  if (!problem) {
    assert(!problem.error().message.empty());
    return 0;
  }
  const c::CoalitionProblem& p = problem.value();
  assert(c::validateProblem(p).ok());
  const auto selected = c::selectEvaders(p);
  assert(selected.size() <= p.evaders.size());
  if (p.pursuers.size() > kMaxPursuersToSolve) return 0;
  const c::Solution exact = c::makeCoalitionSolver("exact")->solve(p);
  const c::Solution every = c::makeCoalitionSolver("enumerate")->solve(p);
  assert(exact.coalition.score == every.coalition.score);
  assert(c::coalitionScore(p, exact.coalition.groups) == exact.coalition.score);
  return 0;
}
