// The algorithms on factored collaborative models (AgentModels::factored, tabular/factored.hpp):
// the factored sampler and the estimators against the exact factored calculus (Monte Carlo with
// its interval), the run's exact records against the joint-space calculus, thread-count
// independence, and the methods that refuse factored models.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/core/methods.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/factored.hpp"
#include "support/common.hpp"
#include "support/graphs.hpp"

namespace mdnpg::core {
namespace {

std::shared_ptr<const tabular::FactoredModel> small_factored(int n, int horizon = 5) {
  tabular::CoopNavOptions o;
  o.rows = 2;
  o.cols = 2;
  o.num_agents = n;
  o.horizon = horizon;
  o.slip = 0.2;
  o.start_uniform = true;
  o.collision = tabular::Collision::PerPair;
  o.seed = 4;
  return std::make_shared<const tabular::FactoredModel>(tabular::cooperative_navigation_factored(o));
}

std::vector<double> theta_of(int d, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t(static_cast<std::size_t>(d));
  for (auto& x : t) x = rng.normal();
  return t;
}

/// max over coordinates of |sample mean - target| / (its standard error), coordinates with a
/// standard error below `floor` compared with |difference| <= floor instead.
double worst_z(const std::vector<std::vector<double>>& samples, const std::vector<double>& target, double floor) {
  const std::size_t N = samples.size(), d = target.size();
  double worst = 0;
  for (std::size_t k = 0; k < d; ++k) {
    double m = 0, q = 0;
    for (const auto& s : samples) m += s[k] / static_cast<double>(N);
    for (const auto& s : samples) q += (s[k] - m) * (s[k] - m);
    const double se = std::sqrt(q / static_cast<double>(N - 1) / static_cast<double>(N));
    const double diff = std::abs(m - target[k]);
    worst = std::max(worst, se > floor ? diff / se : (diff <= floor ? 0.0 : INFINITY));
  }
  return worst;
}

TEST(FactoredRun, TheSamplerDrawsTheFactoredModel) {
  // REINFORCE g(tau) of agent 1 on sampled factored trajectories has mean grad V_1 (eq. `eq: grad2`,
  // the factored calculus): each coordinate's sample mean lies within 5 standard errors of it
  // (two-sided normal tail 5.7e-7 per coordinate, d = 60). Negative control: agent 0's gradient.
  const auto f = small_factored(3);
  const int d = f->parametrization()->num_params();
  const tabular::SoftmaxPolicy<double> pol(f->parametrization(), theta_of(d, 8));
  const auto table = tabular::policy_table(pol);
  std::vector<std::vector<double>> g1;
  Rng rng(derive_seed(77, 0));
  for (int b = 0; b < 20000; ++b) {
    const auto tau = sample_trajectory(*f, 1, table, rng);
    ASSERT_EQ(tau.decisions_per_step, 3);
    ASSERT_EQ(tau.actions.size(), 15u);
    g1.push_back(reinforce_gradient(tau, pol, evaluate_on(tau, pol, table), f->gamma(), 0.0));
  }
  EXPECT_LE(worst_z(g1, tabular::analyze_agent(*f, 1, pol, {true, false, false}).gradient, 1e-12), 5.0);
  EXPECT_GT(worst_z(g1, tabular::analyze_agent(*f, 0, pol, {true, false, false}).gradient, 1e-12), 5.0);
}

TEST(FactoredRun, TheEstimatorsMeansAreTheFactoredCalculusByEnumeration) {
  // Exact expectations: every trajectory of the joint space of 2 agents (2x2 grid, H = 2, fixed
  // starts: (25 x 4)^2 trajectories), read as a factored trajectory, weighted by its probability.
  // E[g] = grad V_i (eq. `eq: grad2`) and E[F_hat] = blockdiag_j F_j (`def fim` with Lemma
  // `lemma: FIM`'s block structure: the cross-agent products have mean 0). Tolerance: a sum of
  // 10^4 terms of size <= H = 2 (scores and returns bounded by H), 2 * 10^4 * 2 u, doubled for
  // the DP route.
  tabular::CoopNavOptions o;
  o.rows = o.cols = 2;
  o.num_agents = 2;
  o.horizon = 2;
  o.slip = 0.2;
  o.seed = 4;
  const tabular::FactoredModel f = tabular::cooperative_navigation_factored(o);
  const int d = f.parametrization()->num_params(), S1 = f.local(1).num_states(), A = f.num_actions();
  const tabular::SoftmaxPolicy<double> pol(f.parametrization(), theta_of(d, 9));
  const auto joint = tabular::joint_model(f);
  const tabular::SoftmaxPolicy<double> jpol(joint.parametrization(), tabular::joint_parameters(f, pol.theta()));
  for (int i = 0; i < 2; ++i) {
    std::vector<double> Eg(static_cast<std::size_t>(d), 0.0), EF(static_cast<std::size_t>(d) * d, 0.0);
    double mass = 0;
    tabular::for_each_trajectory(joint.agent(i), jpol, [&](const tabular::TrajectoryVisit& v) {
      Trajectory tau;
      tau.decisions_per_step = 2;
      for (int s : v.states) tau.states.insert(tau.states.end(), {s / S1, f.state_offset(1) + s % S1});
      for (int a : v.actions) tau.actions.insert(tau.actions.end(), {a / A, a % A});
      tau.rewards.assign(v.rewards.begin(), v.rewards.end());
      const auto on = evaluate_on(tau, pol);
      const auto g = reinforce_gradient(tau, pol, on, f.gamma(), 0.0);
      const auto F = sampled_fisher(tau, pol, on).to_dense();
      for (std::size_t k = 0; k < g.size(); ++k) Eg[k] += v.probability * g[k];
      for (std::size_t k = 0; k < F.size(); ++k) EF[k] += v.probability * F[k];
      mass += v.probability;
    });
    const double tol = 2.0 * 2.0 * 1e4 * 2.0 * test::kU;
    EXPECT_NEAR(mass, 1.0, tol);
    const auto exact = tabular::analyze_agent(f, i, pol, {true, true, false});
    EXPECT_LE(test::max_abs_diff(Eg, exact.gradient), tol) << "agent " << i;
    const auto Fx = exact.fisher.to_dense();
    EXPECT_LE(test::max_abs_diff(EF, Fx), tol) << "agent " << i;
    // Negative controls: the other agent's gradient, and the Fisher matrix of the joint-state
    // product policy's per-state blocks without the factoring (F scaled by 1 + 1e-6 on its diagonal).
    EXPECT_GT(test::max_abs_diff(Eg, tabular::analyze_agent(f, 1 - i, pol, {true, false, false}).gradient), 1e3 * tol);
    auto wrong = Fx;
    for (int k = 0; k < d; ++k) wrong[static_cast<std::size_t>(k) * d + k] *= 1.0 + 1e-6;
    EXPECT_GT(test::max_abs_diff(EF, wrong), 10 * tol);
  }
}

TEST(FactoredRun, TheRunsExactRecordsAreTheJointSpaceValues) {
  // MDNPG (sampled Fisher, as the experiments) on 3 agents: V(thetabar^t) and ||grad V(thetabar^t)||^2
  // of the records, computed by the factored calculus, against the joint-space calculus at the
  // recorded iterates. Tolerance: both routes are DPs of H = 5 steps over rows of at most
  // 5^3 x 2^3 products of numbers <= 1, so each differs from the exact value by at most
  // 2 H^2 * 1000 u; the squared norm of a gradient of d = 60 entries bounded by H scales it by 2 d H.
  const auto f = small_factored(3);
  const auto models = AgentModels::of(f);
  MdnpgOptions o;
  o.iterations = 6;
  o.step_size = 0.05;
  o.sampled_fisher = true;
  o.seed = 5;
  RunControl ctl;
  ctl.keep_iterates = true;
  const InProcessCommunicator comm(test::ring_W(3));
  const auto r = run_mdnpg(models, comm, initial_parameters(models), o, ctl);
  ASSERT_EQ(r.records.size(), 7u);
  const auto joint = tabular::joint_model(*f);
  const double tol_v = 2.0 * 25 * 1000 * test::kU;
  const double tol_g = 2.0 * 60 * 5 * tol_v;
  double moved = 0;
  for (std::size_t t = 0; t < r.records.size(); ++t) {
    const Eigen::VectorXd bar = r.theta_history[t].rowwise().mean();
    const std::vector<double> x(bar.data(), bar.data() + bar.size());
    const tabular::SoftmaxPolicy<double> jp(joint.parametrization(), tabular::joint_parameters(*f, x));
    const auto an = tabular::analyze(joint.team(), jp, {true, false, false});
    const auto g = tabular::fold_joint_gradient(*f, an.gradient);
    double g2 = 0;
    for (double v : g) g2 += v * v;
    EXPECT_NEAR(r.records[t].value_at_mean, an.value, tol_v) << "t = " << t;
    EXPECT_NEAR(r.records[t].grad_norm2_at_mean, g2, tol_g) << "t = " << t;
    moved = std::max(moved, std::abs(r.records[t].value_at_mean - r.records[0].value_at_mean));
  }
  // The comparison is not at one point only: the run moved V by more than the tolerance.
  EXPECT_GT(moved, 1e3 * tol_v);
}

TEST(FactoredRun, RunsAreBitIdenticalForAnyThreadCount) {
  const auto f = small_factored(4);
  const auto models = AgentModels::of(f);
  const InProcessCommunicator comm(test::ring_W(4));
  for (const char* method : {"mdnpg", "mdpgt", "exact-npg", "noisy-npg"}) {
    CommonOptions c{.step_size = 0.05, .iterations = 4, .seed = 3};
    c.threads = 1;
    const auto a = run_method(method, models, comm, initial_parameters(models), c);
    c.threads = 2;
    const auto b = run_method(method, models, comm, initial_parameters(models), c);
    ASSERT_EQ(a.records.size(), b.records.size()) << method;
    EXPECT_EQ(a.theta_final, b.theta_final) << method;
    for (std::size_t t = 0; t < a.records.size(); ++t)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.records[t].value_at_mean),
                std::bit_cast<std::uint64_t>(b.records[t].value_at_mean))
          << method << " t = " << t;
    // Negative control: another seed changes the sampling methods' iterates.
    if (std::string(method) == "mdnpg" || std::string(method) == "mdpgt") {
      c.seed = 4;
      EXPECT_NE(run_method(method, models, comm, initial_parameters(models), c).theta_final, a.theta_final) << method;
    }
  }
}

TEST(FactoredRun, MethodsOutsideTheMdnpgLoopAndTheExactDetailRefuseFactoredModels) {
  const auto f = small_factored(2);
  const auto models = AgentModels::of(f);
  const InProcessCommunicator comm(test::ring_W(2));
  try {
    run_method("entropy-pg", models, comm, initial_parameters(models), {.iterations = 2});
    ADD_FAILURE() << "entropy-pg accepted a factored model";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("factored models run with the methods of the MDNPG loop"), std::string::npos)
        << e.what();
  }
  RunControl ctl;
  ctl.exact_detail = true;
  EXPECT_THROW(run_mdnpg(models, comm, initial_parameters(models), MdnpgOptions{}, ctl), InvalidInput);
  // A graph of another size is refused naming both counts.
  EXPECT_THROW(run_mdnpg(models, InProcessCommunicator(test::ring_W(3)), initial_parameters(models), MdnpgOptions{}),
               InvalidInput);
}

}  // namespace
}  // namespace mdnpg::core
