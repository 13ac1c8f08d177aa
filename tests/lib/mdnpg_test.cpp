// MDNPG (Algorithm `alg: moentum pg`): the identities of the dynamic average consensus at every
// step, the reference configurations (n = 1 is single-agent momentum NPG; exact gradients on the
// complete graph), and bit-reproducibility from the seed.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "support/models.hpp"

namespace mdnpg::core {
namespace {

AgentModels tiny_multitask(int n, int S = 4, int A = 3, int H = 5) {
  AgentModels m;
  for (int i = 0; i < n; ++i) m.mdps.push_back(test::random_tiny_mdp(100 + static_cast<std::uint64_t>(i), {.S = S, .A = A, .H = H, .gamma = 0.9}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  return m;
}

Eigen::MatrixXd ring_W(int n) {  // (I + A)/3, the paper's ring
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    W(i, i) += 1.0 / 3;
    W(i, (i + 1) % n) += 1.0 / 3;
    W(i, (i + n - 1) % n) += 1.0 / 3;
  }
  return W;
}

TEST(MdnpgTest, AverageTrackingIdentitiesHoldAtEveryStep) {
  const auto m = tiny_multitask(5);
  const InProcessCommunicator comm(ring_W(5));
  MdnpgOptions o;
  o.iterations = 30;
  o.step_size = 0.1;
  o.seed = 3;
  const auto res = run_mdnpg(m, comm, std::vector<double>(12, 0.0), o);
  ASSERT_EQ(res.records.size(), 31u);
  for (const auto& r : res.records) {
    // ybar^{t+1} = vbar^t and thetabar^{t+1} = thetabar^t + eta dbar^t need only 1^T W = 1^T;
    // each mixing is n-term sums of entries of size <= max|y| (|g| <= H sqrt2 (H + |b|) ~ 40 here):
    // rounding n u max|y| per mixing, accumulated over t + 1 mixings: (t + 1) n u 40 <~ 1e-12.
    EXPECT_LT(r.tracker_identity_residual, (r.t + 1) * 5 * tol::kUnitRoundoff * 400) << "t " << r.t;
    EXPECT_LT(r.mean_update_identity_residual, 5 * tol::kUnitRoundoff * 400) << "t " << r.t;
  }
  // Negative control: a row-stochastic but not column-stochastic W breaks the tracker identity.
  Eigen::MatrixXd Wr = ring_W(5);
  Wr.row(0) << 0.8, 0.2, 0, 0, 0;
  const auto bad = run_mdnpg(m, InProcessCommunicator(Wr), std::vector<double>(12, 0.0), o);
  double worst = 0;
  for (const auto& r : bad.records) worst = std::max(worst, r.tracker_identity_residual);
  EXPECT_GT(worst, 1e-6);
}

TEST(MdnpgTest, OneAgentIsSingleAgentMomentumNpg) {
  // n = 1, W = [1]: y^{t+1} = v^t, and the iteration is theta^{t+1} = theta^t + eta H(theta^t) v^t
  // with the momentum estimator; replay it by hand with the same random stream.
  auto m = tiny_multitask(1);
  MdnpgOptions o;
  o.iterations = 15;
  o.step_size = 0.2;
  o.momentum = 0.3;
  o.seed = 11;
  RunControl ctl;
  ctl.keep_iterates = true;
  const auto res = run_mdnpg(m, InProcessCommunicator(Eigen::MatrixXd::Identity(1, 1)), std::vector<double>(12, 0.0), o, ctl);
  // The replay keeps the tracker y^{t+2} = y^{t+1} + v^{t+1} - v^t (= v^{t+1} in exact arithmetic)
  // to be bit-identical; the plain momentum-NPG replay (d from v) agrees to rounding: each step
  // adds u (|y| + |v|) ~ 1e-14 to the direction, amplified by eta ||H|| <= 0.2 / eps = 20 and by
  // the policy's sensitivity over 15 steps; 1e-9 leaves a wide margin.
  for (bool tracker_form : {true, false}) {
    Rng rng(derive_seed(11, 0));
    const auto& mdp = m.mdps[0];
    std::vector<double> theta(12, 0.0);
    auto pol = tabular::tabular_softmax(4, 3, theta);
    auto v = reinforce_gradient(sample_trajectory(mdp, tabular::policy_table(pol), rng), pol, mdp.gamma(), 0.0);
    auto y = v;
    for (int t = 0; t <= o.iterations; ++t) {
      const Eigen::VectorXd got = res.theta_history[static_cast<std::size_t>(t)].col(0);
      for (std::size_t k = 0; k < 12; ++k) {
        if (tracker_form) ASSERT_EQ(got(static_cast<Eigen::Index>(k)), theta[k]) << "t " << t;
        else ASSERT_NEAR(got(static_cast<Eigen::Index>(k)), theta[k], 1e-9) << "t " << t;
      }
      const auto an = tabular::analyze(mdp, pol);
      const auto d = apply_preconditioner_tabular(tabular::policy_table(pol), an.average_occupancy, tracker_form ? y : v,
                                                  o.preconditioner);
      std::vector<double> next = theta;
      for (std::size_t k = 0; k < 12; ++k) next[k] += o.step_size * d[k];
      const auto p_next = tabular::tabular_softmax(4, 3, next);
      const auto tau = sample_trajectory(mdp, tabular::policy_table(p_next), rng);
      const auto v_next = momentum_estimate(tau, v, pol, p_next, mdp.gamma(), 0.0, o.momentum);
      for (std::size_t k = 0; k < 12; ++k) y[k] = y[k] + v_next[k] - v[k];
      v = v_next;
      theta = next;
      pol = p_next;
    }
  }
  for (const auto& r : res.records) {
    EXPECT_EQ(r.consensus_error, 0.0);
    EXPECT_EQ(r.tracking_error, 0.0);
  }
}

TEST(MdnpgTest, ExactGradientsOnTheCompleteGraphTakeTheAveragedPreconditionedStep) {
  // theta^1 = thetabar^0 + eta mean_j(H_j) mean_j(grad V_j(thetabar^0)) (STYLE.md 8.6).
  const int n = 3;
  const auto m = tiny_multitask(n);
  MdnpgOptions o;
  o.gradient = GradientSource::Exact;
  o.iterations = 1;
  o.step_size = 0.3;
  const Eigen::MatrixXd J = Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const auto theta0 = test::random_theta(4, 12);
  const auto res = run_mdnpg(m, InProcessCommunicator(J), theta0, o);
  std::vector<double> gbar(12, 0.0);
  for (const auto& mdp : m.mdps) {
    const auto g = tabular::policy_gradient(mdp, tabular::tabular_softmax(4, 3, theta0));
    for (std::size_t k = 0; k < 12; ++k) gbar[k] += g[k] / n;
  }
  std::vector<double> expect = theta0;
  for (const auto& mdp : m.mdps) {
    const auto p = tabular::tabular_softmax(4, 3, theta0);
    const auto d = apply_preconditioner_tabular(tabular::policy_table(p), tabular::analyze(mdp, p).average_occupancy, gbar, o.preconditioner);
    for (std::size_t k = 0; k < 12; ++k) expect[k] += o.step_size * d[k] / n;
  }
  // theta^1 column 0 after one step (theta_final holds theta^{T+1} = theta^2, so recompute with T = 0).
  o.iterations = 0;
  const auto one = run_mdnpg(m, InProcessCommunicator(J), theta0, o);
  // Preconditioned directions are O(||g||/eps) = O(1e2); rounding of a few n-term sums: 1e-12.
  for (int i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 12; ++k) EXPECT_NEAR(one.theta_final(static_cast<Eigen::Index>(k), i), expect[k], 1e-11);
  EXPECT_EQ(res.records[0].consensus_error, 0.0);  // all agents start equal
}

TEST(MdnpgTest, RunsAreBitReproducibleFromTheRootSeed) {
  const auto m = tiny_multitask(4);
  const InProcessCommunicator comm(ring_W(4));
  MdnpgOptions o;
  o.iterations = 10;
  o.seed = 99;
  const auto a = run_mdnpg(m, comm, std::vector<double>(12, 0.0), o);
  const auto b = run_mdnpg(m, comm, std::vector<double>(12, 0.0), o);
  EXPECT_EQ(a.theta_final, b.theta_final);
  o.seed = 100;
  const auto c = run_mdnpg(m, comm, std::vector<double>(12, 0.0), o);
  EXPECT_NE(a.theta_final, c.theta_final);
}

TEST(MdnpgTest, ResultsDoNotDependOnTheThreadCount) {
  const auto m = tiny_multitask(5);
  const InProcessCommunicator comm(ring_W(5));
  MdnpgOptions o;
  o.iterations = 12;
  o.seed = 42;
  o.sampled_fisher = true;
  o.threads = 1;
  const auto a = run_mdnpg(m, comm, std::vector<double>(12, 0.0), o);
  o.threads = 3;
  const auto b = run_mdnpg(m, comm, std::vector<double>(12, 0.0), o);
  EXPECT_EQ(a.theta_final, b.theta_final);
  for (std::size_t t = 0; t < a.records.size(); ++t) {
    EXPECT_EQ(a.records[t].grad_norm2_avg, b.records[t].grad_norm2_avg);
    EXPECT_EQ(a.records[t].tracking_error, b.records[t].tracking_error);
  }
  // Negative control: the sampled Fisher changes the run (it is really used).
  o.sampled_fisher = false;
  EXPECT_NE(run_mdnpg(m, comm, std::vector<double>(12, 0.0), o).theta_final, a.theta_final);
}

TEST(MdnpgTest, InvalidOptionsAreRejected) {
  const auto m = tiny_multitask(2);
  const InProcessCommunicator comm(ring_W(2));
  MdnpgOptions o;
  o.momentum = 1.5;
  EXPECT_THROW(run_mdnpg(m, comm, std::vector<double>(12, 0.0), o), InvalidInput);
  o.momentum = 0.5;
  o.step_size = -1;
  EXPECT_THROW(run_mdnpg(m, comm, std::vector<double>(12, 0.0), o), InvalidInput);
  o.step_size = 0.1;
  EXPECT_THROW(run_mdnpg(m, comm, std::vector<double>(11, 0.0), o), InvalidInput);
  EXPECT_THROW(run_mdnpg(m, InProcessCommunicator(ring_W(3)), std::vector<double>(12, 0.0), o), InvalidInput);
}

}  // namespace
}  // namespace mdnpg::core
