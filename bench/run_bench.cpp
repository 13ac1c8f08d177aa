// Benchmark of an MDNPG agent-iteration (Algorithm `alg: moentum pg`) at the sampling floor: the
// paper's multi-task GridWorld (5 agents on the ring W = (I + A)/3, B = 1, H = 100, the sampled
// Fisher of its experiments), one thread, against baselines measured in the same run:
//  * records off (RunControl::exact_every = 0) against the sampling floor: per agent-iteration,
//    the policy's table pi(.|s) (tabular::policy_table: every implementation needs pi at the
//    current parameter to draw from it), one trajectory of H steps drawn from it
//    (sample_trajectory) and its scores accumulated (reinforce_gradient, pi read from the table)
//    -- what any implementation of a REINFORCE-type estimator must do;
//  * exact records every iteration (exact_every = 1) against the floor of the dynamic programs
//    they need: n + 1 global objectives of n models per iteration, i.e. n (n + 1) exact gradient
//    DPs (tabular::analyze), per agent.
// Run: build/bin/run_bench [T] (T iterations, default 200; about a minute). The last line is a JSON
// object with ms_per_agent_iteration and sampling_floor_ms_per_agent_iteration (and the rest).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/graph.hpp"
#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/random.hpp"

namespace {

using namespace mdnpg;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

core::AgentModels paper_models() {
  const auto mt = tabular::gridworld_multitask(tabular::RewardScale::Paper, 0.99, 100);
  core::AgentModels m;
  m.mdps = mt.tasks();
  m.parametrization = mt.parametrization();
  return m;
}

/// ms per agent-iteration of MDNPG with the given record cadence (checksum: V at the final mean).
double mdnpg_ms(const core::AgentModels& m, const core::Communicator& comm, int T, int exact_every, double* check) {
  core::MdnpgOptions o;
  o.iterations = T;
  o.sampled_fisher = true;
  o.batch_size = 1;
  o.seed = 7;
  core::RunControl ctl;
  ctl.exact_every = exact_every;
  const std::vector<double> theta0(static_cast<std::size_t>(m.parametrization->num_params()), 0.0);
  const auto t0 = Clock::now();
  const auto res = core::run_mdnpg(m, comm, theta0, o, ctl);
  const double s = seconds_since(t0);
  *check = res.theta_final.sum();
  return 1e3 * s / (static_cast<double>(comm.num_agents()) * (T + 1));
}

/// The sampling floor: per agent-iteration one trajectory and its accumulated scores.
double sampling_floor_ms(const core::AgentModels& m, int n, int T, double* check) {
  const std::vector<double> theta0(static_cast<std::size_t>(m.parametrization->num_params()), 0.0);
  const tabular::SoftmaxPolicy<double> p(m.parametrization, theta0);
  std::vector<Rng> rng;
  for (int i = 0; i < n; ++i) rng.emplace_back(derive_seed(7, static_cast<std::uint64_t>(i)));
  double acc = 0;
  const auto t0 = Clock::now();
  for (int t = 0; t <= T; ++t)
    for (int i = 0; i < n; ++i) {
      const auto& mdp = m.mdps[static_cast<std::size_t>(i)];
      const auto table = tabular::policy_table(p);
      const auto tau = core::sample_trajectory(mdp, table, rng[static_cast<std::size_t>(i)]);
      acc += core::reinforce_gradient(tau, p, core::evaluate_on(tau, p, table), mdp.gamma(), 0.0)[0];
    }
  const double s = seconds_since(t0);
  *check = acc;
  return 1e3 * s / (static_cast<double>(n) * (T + 1));
}

/// The floor of the exact records: n (n + 1) gradient DPs per iteration, per agent.
double dp_floor_ms(const core::AgentModels& m, int n, int iterations, double* check) {
  const std::vector<double> theta0(static_cast<std::size_t>(m.parametrization->num_params()), 0.0);
  const tabular::SoftmaxPolicy<double> p(m.parametrization, theta0);
  double acc = 0;
  const auto t0 = Clock::now();
  for (int t = 0; t < iterations; ++t)
    for (int k = 0; k < n * (n + 1); ++k)
      acc += tabular::analyze(m.mdps[static_cast<std::size_t>(k % n)], p, {true, false, false}).value;
  const double s = seconds_since(t0);
  *check = acc;
  return 1e3 * s / (static_cast<double>(n) * iterations);
}

}  // namespace

int main(int argc, char** argv) {
  const int T = argc > 1 ? std::atoi(argv[1]) : 200;
  if (T < 1) {
    std::fprintf(stderr, "run_bench: T = %s: violated constraint: an integer >= 1\n", argv[1]);
    return 2;
  }
  const auto m = paper_models();
  const int n = static_cast<int>(m.mdps.size());
  const core::InProcessCommunicator comm(graph::mixing_matrix(graph::ring_graph(n), graph::WeightScheme::Uniform));
  double c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  const double floor_ms = sampling_floor_ms(m, n, T, &c1);
  const double off_ms = mdnpg_ms(m, comm, T, 0, &c2);
  const int Te = std::max(1, T / 10);  // exact records cost ~n^2 DPs per iteration: a shorter run
  const double dp_ms = dp_floor_ms(m, n, Te, &c3);
  const double every_ms = mdnpg_ms(m, comm, Te, 1, &c4);
  std::printf("paper multi-task GridWorld, n = %d ring, B = 1, H = 100, sampled Fisher, one thread\n", n);
  std::printf("records off (T = %d):      %.4f ms per agent-iteration; sampling floor %.4f ms: ratio %.2f\n", T, off_ms,
              floor_ms, off_ms / floor_ms);
  std::printf("exact records (T = %d):    %.4f ms per agent-iteration; n(n+1) DPs %.4f ms: ratio %.2f\n", Te, every_ms,
              dp_ms, every_ms / dp_ms);
  std::printf("(checksums %.6g %.6g %.6g %.6g)\n", c1, c2, c3, c4);
  std::printf(
      "{\"ms_per_agent_iteration\": %.6g, \"sampling_floor_ms_per_agent_iteration\": %.6g, \"ratio\": %.4g, "
      "\"exact_records_ms_per_agent_iteration\": %.6g, \"dp_floor_ms_per_agent_iteration\": %.6g, "
      "\"exact_ratio\": %.4g, \"iterations\": %d, \"agents\": %d}\n",
      off_ms, floor_ms, off_ms / floor_ms, every_ms, dp_ms, every_ms / dp_ms, T, n);
  return 0;
}
