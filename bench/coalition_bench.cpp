// Coalition solvers: `exact` against `enumerate` on the paper instance (DESIGN §4's worked example), and
// `exact` alone on large instances (pursuers × evaders, Ψ = 4), without and with tied groups.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/world/rng.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;

namespace {

c::CoalitionProblem paperInstance(bool tying) {
  c::CoalitionProblem p;
  p.pursuers = {{0, {2, 3}, 3, 4},    {1, {10, 70}, 0, 0}, {2, {40, 40}, 1, 5}, {3, {79, 0}, 2, 2},
                {4, {20, 20}, 5, 10}, {5, {60, 15}, 0, 3}, {6, {33, 61}, 4, 6}, {7, {70, 70}, 1, 1},
                {8, {5, 45}, 0, 0},   {9, {50, 50}, 2, 7}};
  p.evaders = {{0, {15, 15}, 4}, {1, {65, 60}, 4}};
  if (tying) p.tying = {{1, {5, 6, 7, 9}, 0.5}};
  return p;
}

c::CoalitionProblem largeInstance(int pursuers, int evaders) {
  pursuit::world::Rng rng(42);
  c::CoalitionProblem p;
  p.width = p.height = 1000;
  for (int i = 0; i < pursuers; ++i) {
    const std::uint32_t ta = rng.below(50);
    p.pursuers.push_back({static_cast<std::uint32_t>(i),
                          {static_cast<int>(rng.below(1000)), static_cast<int>(rng.below(1000))},
                          ta ? rng.below(ta + 1) : 0,
                          ta});
  }
  for (int j = 0; j < evaders; ++j)
    p.evaders.push_back({static_cast<std::uint32_t>(j),
                         {static_cast<int>(rng.below(1000)), static_cast<int>(rng.below(1000))},
                         4});
  return p;
}

// Adds `groups` tied groups of Ψ = 4, values in [0.3, 1) (ids are indices in largeInstance). `near`: the
// members are drawn from the 8 pursuers nearest their evader, and the evaders from a pool of groups / 2, so
// tied groups of one evader overlap and compete; otherwise random evaders get random pursuers from
// anywhere on the grid, which the bound's assignment splits.
void addTiedGroups(c::CoalitionProblem& p, int groups, bool near) {
  pursuit::world::Rng rng(7);
  std::vector<std::uint32_t> pool;
  for (const auto& e : p.evaders) pool.push_back(e.id);
  if (near) {
    for (int k = 0; k < groups / 2; ++k)
      std::swap(pool[k], pool[k + rng.below(static_cast<std::uint32_t>(pool.size()) - k)]);
    pool.resize(std::max(1, groups / 2));
  }
  while (static_cast<int>(p.tying.size()) < groups) {
    const c::EvaderInput& e = p.evaders[pool[rng.below(static_cast<std::uint32_t>(pool.size()))]];
    std::vector<std::uint32_t> candidates;
    for (const auto& q : p.pursuers) candidates.push_back(q.id);
    if (near) {
      auto distance = [&](std::uint32_t id) {
        return std::hypot(p.pursuers[id].pos.x - e.pos.x, p.pursuers[id].pos.y - e.pos.y);
      };
      std::partial_sort(candidates.begin(), candidates.begin() + 8, candidates.end(),
                        [&](std::uint32_t a, std::uint32_t b) { return distance(a) < distance(b); });
      candidates.resize(8);
    }
    for (std::uint32_t k = 0; k < e.required; ++k)
      std::swap(candidates[k], candidates[k + rng.below(static_cast<std::uint32_t>(candidates.size()) - k)]);
    std::vector<std::uint32_t> members(candidates.begin(), candidates.begin() + e.required);
    std::sort(members.begin(), members.end());
    const bool listed = std::any_of(p.tying.begin(), p.tying.end(), [&](const proto::TyingEntry& t) {
      return t.evader == e.id && t.pursuers == members;
    });
    if (!listed) p.tying.push_back({e.id, members, 0.3 + 0.7 * rng.uniform()});
  }
}

void solve(benchmark::State& state, const char* solver, const c::CoalitionProblem& p) {
  const auto s = c::makeCoalitionSolver(solver);
  for (auto _ : state) benchmark::DoNotOptimize(s->solve(p));
}

void BM_PaperExact(benchmark::State& state) { solve(state, "exact", paperInstance(state.range(0))); }
void BM_PaperEnumerate(benchmark::State& state) { solve(state, "enumerate", paperInstance(state.range(0))); }
void BM_LargeExact(benchmark::State& state) {
  solve(state, "exact", largeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
}
void BM_LargeExactTied(benchmark::State& state) {
  c::CoalitionProblem p = largeInstance(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  addTiedGroups(p, static_cast<int>(state.range(2)), state.range(3) != 0);
  solve(state, "exact", p);
}

}  // namespace

BENCHMARK(BM_PaperExact)->Arg(0)->Arg(1)->ArgName("tying")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperEnumerate)->Arg(0)->Arg(1)->ArgName("tying")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LargeExact)
    ->Args({100, 25})
    ->Args({500, 125})
    ->Args({1000, 250})
    ->ArgNames({"pursuers", "evaders"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LargeExactTied)
    ->ArgsProduct({{1000}, {250}, {5, 20}, {1, 0}})
    ->ArgNames({"pursuers", "evaders", "tied", "near"})
    ->Unit(benchmark::kMillisecond);
