// Benchmark of the factored exact calculus (tabular/factored.hpp) on cooperative navigation
// (5x5 grid, slip 0.1, H = 20, per-pair collisions): the team objective V and grad V of 16
// agents (16 single chains, 120 pair chains of 625 states), against two baselines measured in
// the same run:
//   - the sum of its parts: one pair-chain analysis (V and grad V on 625 states x 25 actions)
//     times the 120 pairs, the floor of the decomposition;
//   - at n = 3, the joint-space calculus (analyze on the 25^3 = 15625-state joint model with
//     125 joint actions) against the factored one: the speed-up of not enumerating.
//   build/bin/factored_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/factored.hpp"

namespace {
using namespace mdnpg::tabular;

const FactoredModel& model(int n) {
  static std::map<int, std::unique_ptr<FactoredModel>> cache;
  auto& m = cache[n];
  if (!m) {
    CoopNavOptions o;
    o.rows = o.cols = 5;
    o.num_agents = n;
    o.horizon = 20;
    o.collision = Collision::PerPair;
    m = std::make_unique<FactoredModel>(cooperative_navigation_factored(o));
  }
  return *m;
}

std::vector<double> theta_for(int d) {
  std::vector<double> th(static_cast<std::size_t>(d));
  for (std::size_t i = 0; i < th.size(); ++i) th[i] = std::sin(0.37 * static_cast<double>(i));
  return th;
}

void BM_FactoredTeamObjective(benchmark::State& state) {
  const auto& f = model(static_cast<int>(state.range(0)));
  const SoftmaxPolicy<double> p(f.parametrization(), theta_for(f.parametrization()->num_params()));
  for (auto _ : state) {
    auto t = team_objective(f, p);
    benchmark::DoNotOptimize(t.value);
  }
  state.counters["pairs"] = static_cast<double>(f.pairs().size());
  state.counters["params"] = f.parametrization()->num_params();
}
BENCHMARK(BM_FactoredTeamObjective)->Arg(16)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_FactoredAgentWithFisher(benchmark::State& state) {
  const auto& f = model(16);
  const SoftmaxPolicy<double> p(f.parametrization(), theta_for(f.parametrization()->num_params()));
  for (auto _ : state) {
    auto a = analyze_agent(f, 0, p, {true, true, false});
    benchmark::DoNotOptimize(a.value);
  }
}
BENCHMARK(BM_FactoredAgentWithFisher)->Unit(benchmark::kMillisecond);

/// Baseline 1: one pair chain's V and grad V (the decomposition's unit of work).
void BM_OnePairChain(benchmark::State& state) {
  const auto& f = model(16);
  const auto th = pair_parameters(f, 0, theta_for(f.parametrization()->num_params()));
  const SoftmaxPolicy<double> p(f.pair_parametrization(0), th);
  for (auto _ : state) {
    auto a = analyze(f.pair_mdp(0, false), p, {true, false, false});
    benchmark::DoNotOptimize(a.value);
  }
  state.counters["states"] = f.pair_mdp(0, false).num_states();
}
BENCHMARK(BM_OnePairChain)->Unit(benchmark::kMillisecond);

/// Baseline 2: the joint-space calculus at n = 3 (team V and grad V of the enumerated model).
void BM_JointSpaceTeam(benchmark::State& state) {
  const auto& f = model(3);
  static const CollaborativeModel joint = joint_model(f);
  const SoftmaxPolicy<double> p(joint.parametrization(),
                                joint_parameters(f, theta_for(f.parametrization()->num_params())));
  for (auto _ : state) {
    auto a = analyze(joint.team(), p, {true, false, false});
    benchmark::DoNotOptimize(a.value);
  }
  state.counters["states"] = joint.num_states();
}
BENCHMARK(BM_JointSpaceTeam)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
