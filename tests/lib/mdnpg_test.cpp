// MDNPG (Algorithm `alg: moentum pg`): the identities of the dynamic average consensus at every
// step, the reference configurations (n = 1 is single-agent momentum NPG; exact gradients on the
// complete graph), and bit-reproducibility from the seed.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"

namespace mdnpg::core {
namespace {

AgentModels tiny_multitask(int n, int S = 4, int A = 3, int H = 5) {
  AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(
        test::random_tiny_mdp(100 + static_cast<std::uint64_t>(i), {.S = S, .A = A, .H = H, .gamma = 0.9}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  return m;
}

using test::ring_W;

TEST(MdnpgTest, AverageTrackingIdentitiesHoldAtEveryStep) {
  const auto m = tiny_multitask(5);
  const InProcessCommunicator comm(ring_W(5));
  MdnpgOptions o;
  o.iterations = 30;
  o.step_size = 0.1;
  o.seed = 3;
  const auto res = run_mdnpg(m, comm, initial_parameters(m), o);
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
  const auto bad = run_mdnpg(m, InProcessCommunicator(Wr), initial_parameters(m), o);
  double worst = 0;
  for (const auto& r : bad.records) worst = std::max(worst, r.tracker_identity_residual);
  EXPECT_GT(worst, 1e-6);
}

// The record's step ||theta^{t+1} - theta^t||^2 against the iterates themselves (mutation 11d0a0bc,
// a sign flipped in it, survived every other test): both are the same n d differences and squares,
// so they agree to 2 n d u of the larger side.
TEST(MdnpgTest, RecordedStepIsTheSquaredDistanceOfConsecutiveIterates) {
  const auto m = tiny_multitask(3);
  MdnpgOptions o;
  o.iterations = 6;
  o.step_size = 0.1;
  o.seed = 4;
  RunControl ctl;
  ctl.keep_iterates = true;
  const auto res = run_mdnpg(m, InProcessCommunicator(ring_W(3)), initial_parameters(m), o, ctl);
  const auto& thetas = res.theta_history;
  ASSERT_EQ(thetas.size(), res.records.size());
  for (std::size_t t = 0; t + 1 < thetas.size(); ++t) {
    const double want = (thetas[t + 1] - thetas[t]).squaredNorm();
    EXPECT_GT(want, 0.0);
    EXPECT_NEAR(res.records[t].step_norm2, want,
                2.0 * static_cast<double>(thetas[t].size()) * tol::kUnitRoundoff * want)
        << "t " << t;
  }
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
  const auto res = run_mdnpg(m, InProcessCommunicator(Eigen::MatrixXd::Identity(1, 1)), initial_parameters(m), o, ctl);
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
        if (tracker_form)
          ASSERT_EQ(got(static_cast<Eigen::Index>(k)), theta[k]) << "t " << t;
        else
          ASSERT_NEAR(got(static_cast<Eigen::Index>(k)), theta[k], 1e-9) << "t " << t;
      }
      const auto an = tabular::analyze(mdp, pol);
      const auto d = apply_preconditioner_tabular(tabular::policy_table(pol), an.average_occupancy,
                                                  tracker_form ? y : v, o.preconditioner);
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
  // theta^1 = thetabar^0 + eta mean_j(H_j) mean_j(grad V_j(thetabar^0)).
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
    const auto d = apply_preconditioner_tabular(tabular::policy_table(p), tabular::analyze(mdp, p).average_occupancy,
                                                gbar, o.preconditioner);
    for (std::size_t k = 0; k < 12; ++k) expect[k] += o.step_size * d[k] / n;
  }
  // theta^1 column 0 after one step (theta_final holds theta^{T+1} = theta^2, so recompute with T = 0).
  o.iterations = 0;
  const auto one = run_mdnpg(m, InProcessCommunicator(J), theta0, o);
  // Preconditioned directions are O(||g||/eps) = O(1e2); rounding of a few n-term sums: 1e-12.
  for (int i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 12; ++k)
      EXPECT_NEAR(one.theta_final(static_cast<Eigen::Index>(k), i), expect[k], 1e-11);
  EXPECT_EQ(res.records[0].consensus_error, 0.0);  // all agents start equal
}

TEST(MdnpgTest, RunsAreBitReproducibleFromTheRootSeed) {
  const auto m = tiny_multitask(4);
  const InProcessCommunicator comm(ring_W(4));
  MdnpgOptions o;
  o.iterations = 10;
  o.seed = 99;
  const auto a = run_mdnpg(m, comm, initial_parameters(m), o);
  const auto b = run_mdnpg(m, comm, initial_parameters(m), o);
  EXPECT_EQ(a.theta_final, b.theta_final);
  o.seed = 100;
  const auto c = run_mdnpg(m, comm, initial_parameters(m), o);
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
  const auto a = run_mdnpg(m, comm, initial_parameters(m), o);
  o.threads = 3;
  const auto b = run_mdnpg(m, comm, initial_parameters(m), o);
  EXPECT_EQ(a.theta_final, b.theta_final);
  for (std::size_t t = 0; t < a.records.size(); ++t) {
    EXPECT_EQ(a.records[t].grad_norm2_avg, b.records[t].grad_norm2_avg);
    EXPECT_EQ(a.records[t].tracking_error, b.records[t].tracking_error);
  }
  // Negative control: the sampled Fisher changes the run (it is really used).
  o.sampled_fisher = false;
  EXPECT_NE(run_mdnpg(m, comm, initial_parameters(m), o).theta_final, a.theta_final);
}

TEST(MdnpgTest, InvalidOptionsAreRejected) {
  const auto m = tiny_multitask(2);
  const InProcessCommunicator comm(ring_W(2));
  MdnpgOptions o;
  o.momentum = 1.5;
  EXPECT_THROW(run_mdnpg(m, comm, initial_parameters(m), o), InvalidInput);
  o.momentum = 0.5;
  o.step_size = -1;
  EXPECT_THROW(run_mdnpg(m, comm, initial_parameters(m), o), InvalidInput);
  o.step_size = 0.1;
  EXPECT_THROW(run_mdnpg(m, comm, std::vector<double>(11, 0.0), o), InvalidInput);
  EXPECT_THROW(run_mdnpg(m, InProcessCommunicator(ring_W(3)), initial_parameters(m), o), InvalidInput);
}

}  // namespace
}  // namespace mdnpg::core

#include "mdnpg/core/baselines.hpp"

namespace mdnpg::core {
namespace {

TEST(MdnpgBaselinesTest, ExactGradientTrackingOnTheCompleteGraphIsCentralizedExactPg) {
  // W = J/n from consensus, exact gradients, H = I: theta^{t+1} = theta^t + eta mean_j grad V_j(theta^t),
  // which is centralized exact PG on V = mean_j V_j. The two loops share no code.
  const int n = 3;
  const auto m = tiny_multitask(n);
  MdnpgOptions o;
  o.gradient = GradientSource::Exact;
  o.preconditioner.kind = PreconditionerKind::Identity;
  o.iterations = 20;
  o.step_size = 0.5;
  const auto theta0 = test::random_theta(8, 12);
  const auto gt = run_mdnpg(m, InProcessCommunicator(Eigen::MatrixXd::Constant(n, n, 1.0 / n)), theta0, o);
  CentralizedExactOptions c;
  c.method = CentralizedMethod::PolicyGradient;
  c.step_size = 0.5;
  c.iterations = 20;
  const auto pg = run_centralized_exact(m, theta0, c);
  // Mixing by J/n adds n-term averaging rounding per step (n u |theta| ~ 1e-15), over 20 steps
  // of a map with Lipschitz constant 1 + eta L (L ~ 10 here): a few 1e-13.
  for (std::size_t k = 0; k < 12; ++k)
    EXPECT_NEAR(gt.theta_final(static_cast<Eigen::Index>(k), 0), pg.theta_final(static_cast<Eigen::Index>(k), 0),
                1e-11);
  for (std::size_t t = 0; t < gt.records.size(); ++t)
    EXPECT_NEAR(gt.records[t].value_at_mean, pg.records[t].value_at_mean, 1e-11);
  // Negative control: the ring is not the complete graph; the iterates differ.
  const auto ring =
      run_mdnpg(m, InProcessCommunicator(ring_W(3) * 0.5 + Eigen::MatrixXd::Identity(3, 3) * 0.5), theta0, o);
  EXPECT_GT((ring.theta_final.col(0) - pg.theta_final.col(0)).norm(), 1e-6);
}

TEST(MdnpgBaselinesTest, ControlledNoiseHasTheStatedCovariance) {
  // v_i^t = grad V_i(theta_i^t) + sigma xi: E||v - gradtilde V||^2 = n d sigma^2 per iteration. The
  // average over T + 1 = 201 iterations of a chi-square with n d = 36 degrees of freedom (times
  // sigma^2) has relative standard deviation sqrt(2 / (36 * 201)) = 1.7%; we allow 6 of them.
  const auto m = tiny_multitask(3);
  MdnpgOptions o;
  o.gradient = GradientSource::ExactPlusNoise;
  o.noise_sigma = 0.3;
  o.iterations = 200;
  o.seed = 4;
  const auto r = run_mdnpg(m, InProcessCommunicator(ring_W(3)), initial_parameters(m), o);
  double mean = 0;
  for (const auto& rec : r.records) mean += rec.estimator_error / static_cast<double>(r.records.size());
  EXPECT_NEAR(mean / (36 * 0.09), 1.0, 6 * 0.017);
  // sigma = 0 is the exact mode, bit for bit.
  o.noise_sigma = 0.0;
  const auto z = run_mdnpg(m, InProcessCommunicator(ring_W(3)), initial_parameters(m), o);
  o.gradient = GradientSource::Exact;
  EXPECT_EQ(z.theta_final, run_mdnpg(m, InProcessCommunicator(ring_W(3)), initial_parameters(m), o).theta_final);
  EXPECT_EQ(z.records.back().estimator_error, 0.0);
}

TEST(MdnpgBaselinesTest, OutputRuleDrawsUniformlyOverAgentsAndIterations) {
  // The paper's theta_out is uniform over {theta_i^t}: the draw is a deterministic function of the
  // seed, covers all (i, t), and its frequencies are uniform (chi-square over 3 x 4 cells, 12000
  // draws: the statistic has mean 11 and sd sqrt(22) ~ 4.7; 40 is > 6 sd).
  std::vector<int> count(12, 0);
  for (std::uint64_t s = 0; s < 12000; ++s) {
    const auto [i, t] = draw_output_index(3, 3, s);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 3);
    ASSERT_GE(t, 0);
    ASSERT_LE(t, 3);
    ++count[static_cast<std::size_t>(t * 3 + i)];
  }
  double chi2 = 0;
  for (int c : count) chi2 += (c - 1000.0) * (c - 1000.0) / 1000.0;
  EXPECT_LT(chi2, 40.0);
  EXPECT_EQ(draw_output_index(5, 100, 9), draw_output_index(5, 100, 9));
}

}  // namespace
}  // namespace mdnpg::core

namespace mdnpg::core {
namespace {

/// The entropy-regularized MDNPG (MdnpgOptions::entropy_weight): replayed from the recorded
/// trajectories and importance weights with entropy_regularized_gradient (g + lambda g_G in one
/// call, where the loop adds lambda g_G to the estimate of V by linearity), v^0 the mean of the
/// batch and v^{t+1} the momentum estimator of g_lambda. Tolerance: each entry is a sum of O(H)
/// products of terms of size |g_lambda| <= H sqrt2 (H + lambda H log A) ~ 60 here, recombined in a
/// different order: 64 H u 60 ~ 4e-13 per step, accumulated over 12 steps of (1-beta)-weighted
/// recursion (<= 12 x): 1e-10 is 20 times that.
TEST(MdnpgTest, EntropyRegularizedEstimatorIsTheMomentumEstimatorOfGLambda) {
  const auto m = tiny_multitask(3);
  const InProcessCommunicator comm(ring_W(3));
  MdnpgOptions o;
  o.iterations = 12;
  o.step_size = 0.2;
  o.momentum = 0.3;
  o.batch_size = 2;
  o.seed = 11;
  o.entropy_weight = 0.7;
  RunControl ctl;
  std::vector<IterationState> states;
  ctl.on_iteration = [&](const IterationRecord&, const IterationState& st) { states.push_back(st); };
  const auto res = run_mdnpg(m, comm, initial_parameters(m), o, ctl);
  ASSERT_EQ(states.size(), 13u);
  const double gamma = m.mdps[0].gamma(), lam = o.entropy_weight, beta = o.momentum;
  const auto pol = [&](const Eigen::MatrixXd& Th, int i) {
    const Eigen::VectorXd c = Th.col(i);
    return tabular::SoftmaxPolicy<double>(m.parametrization, std::vector<double>(c.data(), c.data() + c.size()));
  };
  const auto vec = [](const std::vector<double>& x) { return Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()); };
  double worst = 0, plain_gap = 0;
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd v0 = Eigen::VectorXd::Zero(states[0].v.rows());
    for (const auto& tau : states[0].initial_batch[static_cast<std::size_t>(i)])
      v0 += vec(entropy_regularized_gradient(tau, pol(states[0].theta, i), gamma, o.baseline, lam)) / o.batch_size;
    worst = std::max(worst, (v0 - states[0].v.col(i)).cwiseAbs().maxCoeff());
    for (std::size_t t = 0; t + 1 < states.size(); ++t) {
      const auto& tau = states[t + 1].trajectories[static_cast<std::size_t>(i)];
      const auto p_new = pol(states[t + 1].theta, i), p_old = pol(states[t].theta, i);
      const double w = states[t + 1].omega[static_cast<std::size_t>(i)];
      const Eigen::VectorXd g_new = vec(entropy_regularized_gradient(tau, p_new, gamma, o.baseline, lam));
      const Eigen::VectorXd g_old = vec(entropy_regularized_gradient(tau, p_old, gamma, o.baseline, lam));
      const Eigen::VectorXd v = beta * g_new + (1 - beta) * (states[t].v.col(i) + g_new - w * g_old);
      worst = std::max(worst, (v - states[t + 1].v.col(i)).cwiseAbs().maxCoeff());
      // The control: the estimator of V alone (lambda = 0 in the replay) is not what the loop ran.
      const Eigen::VectorXd g0n = vec(entropy_regularized_gradient(tau, p_new, gamma, o.baseline, 0.0));
      const Eigen::VectorXd g0o = vec(entropy_regularized_gradient(tau, p_old, gamma, o.baseline, 0.0));
      const Eigen::VectorXd v0t = beta * g0n + (1 - beta) * (states[t].v.col(i) + g0n - w * g0o);
      plain_gap = std::max(plain_gap, (v0t - states[t + 1].v.col(i)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(plain_gap, 1e-3);
  EXPECT_EQ(res.completed_iterations, 13);
  // Refusals: a negative weight, an exact gradient source, the exact detail.
  o.entropy_weight = -0.1;
  EXPECT_THROW(run_mdnpg(m, comm, initial_parameters(m), o), InvalidInput);
  o.entropy_weight = 0.5;
  o.gradient = GradientSource::Exact;
  EXPECT_THROW(run_mdnpg(m, comm, initial_parameters(m), o), InvalidInput);
  o.gradient = GradientSource::Reinforce;
  RunControl detail;
  detail.exact_detail = true;
  EXPECT_THROW(run_mdnpg(m, comm, initial_parameters(m), o, detail), InvalidInput);
}

}  // namespace
}  // namespace mdnpg::core
