// Coalition solvers: `exact` against `enumerate` on the paper instance (DESIGN §4's worked example), and
// `exact` alone on large instances (pursuers × evaders, Ψ = 4).
#include <benchmark/benchmark.h>

#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/world/rng.hpp"

namespace c = pursuit::coordinator;

namespace {

c::CoalitionProblem paperInstance(bool tying) {
  c::CoalitionProblem p;
  p.pursuers = {{0, {2, 3}, 3, 4},   {1, {10, 70}, 0, 0}, {2, {40, 40}, 1, 5}, {3, {79, 0}, 2, 2},
                {4, {20, 20}, 5, 10}, {5, {60, 15}, 0, 3}, {6, {33, 61}, 4, 6}, {7, {70, 70}, 1, 1},
                {8, {5, 45}, 0, 0},  {9, {50, 50}, 2, 7}};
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
                          ta ? rng.below(ta + 1) : 0, ta});
  }
  for (int j = 0; j < evaders; ++j)
    p.evaders.push_back({static_cast<std::uint32_t>(j),
                         {static_cast<int>(rng.below(1000)), static_cast<int>(rng.below(1000))}, 4});
  return p;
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

}  // namespace

BENCHMARK(BM_PaperExact)->Arg(0)->Arg(1)->ArgName("tying")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperEnumerate)->Arg(0)->Arg(1)->ArgName("tying")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LargeExact)->Args({100, 25})->Args({500, 125})->Args({1000, 250})->ArgNames({"pursuers", "evaders"})
    ->Unit(benchmark::kMillisecond);
