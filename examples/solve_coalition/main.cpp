// solve_coalition: the worked example of DESIGN §4, solved with the exact solver through the public
// coordinator API, then agreed on by its ten pursuers with the decentralized agreement of DESIGN §5 (their
// messages carried by a queue in this process, no network). Prints each coalition and its TSD, and the DDS
// vendor the installed pursuit::dds was built on. Exit 1 if the pursuers do not all decide the optimum.
#include <cstdint>
#include <cstdio>
#include <deque>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/dds/dds_bus.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;

namespace {

// 80×80, η = 1, 1, 1: pursuers (id, position, ts, ta) and two evaders that need four pursuers each.
c::CoalitionProblem workedExample() {
  c::CoalitionProblem p;
  p.width = p.height = 80;
  p.pursuers = {{0, {2, 3}, 3, 4},    {1, {10, 70}, 0, 0}, {2, {40, 40}, 1, 5}, {3, {79, 0}, 2, 2},
                {4, {20, 20}, 5, 10}, {5, {60, 15}, 0, 3}, {6, {33, 61}, 4, 6}, {7, {70, 70}, 1, 1},
                {8, {5, 45}, 0, 0},   {9, {50, 50}, 2, 7}};
  p.evaders = {{0, {15, 15}, 4}, {1, {65, 60}, 4}};
  return p;
}

std::string describe(const c::Coalition& coalition) {
  std::string text;
  for (const c::Group& g : coalition.groups) {
    text += "evader " + std::to_string(g.evader) + ":";
    for (std::uint32_t id : g.pursuers) text += " " + std::to_string(id);
    text += " | ";
  }
  char tsd[32];
  std::snprintf(tsd, sizeof tsd, "TSD %.6f", coalition.tsd);
  return text + tsd;
}

using Message = std::variant<proto::SkillAdvertMsg, proto::RoleProposalMsg, proto::RoleCommitMsg>;

// Every pursuer runs its own Agreement; what one publishes reaches every other one, in order, at once.
std::vector<c::Agreement> agree(const c::CoalitionProblem& problem) {
  c::EpochInputs inputs;
  inputs.epoch = 1;
  inputs.width = problem.width;
  inputs.height = problem.height;
  inputs.weights = problem.weights;
  inputs.evaders = problem.evaders;
  std::set<std::uint32_t> live;
  for (const c::PursuerInput& p : problem.pursuers) {
    inputs.pursuers[p.id] = p.pos;
    live.insert(p.id);
  }
  std::vector<c::Agreement> agents;
  for (const c::PursuerInput& p : problem.pursuers) agents.emplace_back(p.id, c::AgreementOptions{});

  std::deque<std::pair<std::size_t, Message>> queue;  // (sender index, message)
  auto take = [&](std::size_t from, const c::AgreementOutput& out) {
    for (const std::string& refusal : out.rejected) std::fprintf(stderr, "refused: %s\n", refusal.c_str());
    if (out.advert) queue.emplace_back(from, *out.advert);
    if (out.proposal) queue.emplace_back(from, *out.proposal);
    if (out.commit) queue.emplace_back(from, *out.commit);
  };
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const c::PursuerInput& p = problem.pursuers[i];
    take(i, agents[i].start(inputs, c::OwnSkills{p.tasks_achieved, p.tasks_affected, {}}, live, 0));
  }
  while (!queue.empty()) {
    auto [from, message] = std::move(queue.front());
    queue.pop_front();
    for (std::size_t to = 0; to < agents.size(); ++to) {
      if (to == from) continue;
      std::visit(
          [&](const auto& m) {
            using M = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<M, proto::SkillAdvertMsg>) take(to, agents[to].onAdvert(m, 0));
            if constexpr (std::is_same_v<M, proto::RoleProposalMsg>) take(to, agents[to].onProposal(m, 0));
            if constexpr (std::is_same_v<M, proto::RoleCommitMsg>) take(to, agents[to].onCommit(m, 0));
          },
          message);
    }
  }
  return agents;
}

}  // namespace

int main() {
  const auto solver = c::makeCoalitionSolver("exact");
  c::CoalitionProblem problem = workedExample();
  if (const auto valid = c::validateProblem(problem); !valid) {
    std::fprintf(stderr, "solve_coalition: invalid instance: %s\n", valid.error().message.c_str());
    return 1;
  }
  const c::Solution plain = solver->solve(problem);
  std::printf("exact: %s | %llu coalitions\n", describe(plain.coalition).c_str(),
              static_cast<unsigned long long>(plain.coalitions.exact));

  c::CoalitionProblem tied = problem;
  tied.tying = {{1, {5, 6, 7, 9}, 0.5}};
  std::printf("exact with Tying({5,6,7,9}, 1) = 0.5: %s\n", describe(solver->solve(tied).coalition).c_str());

  const std::vector<c::Agreement> agents = agree(problem);
  std::size_t agreeing = 0;
  for (const c::Agreement& a : agents)
    if (a.decision() && a.decision()->coalition.groups == plain.coalition.groups) ++agreeing;
  if (agreeing != agents.size()) {
    std::fprintf(stderr, "solve_coalition: %zu of %zu pursuers decided the optimum\n", agreeing,
                 agents.size());
    return 1;
  }
  std::printf("agreement: %zu pursuers decided in round %u: %s\n", agents.size(), agents[0].decision()->round,
              describe(agents[0].decision()->coalition).c_str());
  std::printf("dds: %s\n", pursuit::dds::ddsVendor().c_str());
  return 0;
}
