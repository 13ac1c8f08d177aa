// The baselines of lib/include/mdnpg/core/baselines.hpp against the exact layer: unbiasedness of
// the entropy-regularised estimator and the SRVR conditional-mean recursion as exact identities
// (enumeration of every trajectory), centralized PG/NPG against the closed form of a one-state
// bandit, the PPO-clip surrogate's gradient (at theta_old, clipped, central differences),
// replays of the loops by hand, determinism from the seed, and option validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mdnpg/core/baselines.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"
#include "support/common.hpp"
#include "support/enumeration.hpp"

namespace mdnpg::core {
namespace {
using tabular::SoftmaxPolicy;
using tabular::TrajectoryVisit;
using test::kU;

using test::to_trajectory;

/// E_{tau ~ p(.|theta)}[f(tau)] exactly, plus sum_tau p(tau) max_k |f_k(tau)| and the number of
/// terms, from which the summation error bound is derived (tol::sum_bound).
struct Expectation {
  std::vector<double> mean;
  double abs_sum = 0;
  long long terms = 0;
  /// Summation error of the enumeration: sum_bound(terms, abs_sum), times 4 for the rounding of
  /// each term itself (a few products of O(H) sums).
  double bound() const { return 4 * tol::sum_bound(static_cast<std::size_t>(terms), abs_sum); }
};
template <class F>
Expectation expectation(const tabular::TabularMdp& m, const SoftmaxPolicy<double>& theta, F f) {
  Expectation e;
  tabular::for_each_trajectory(m, theta, [&](const TrajectoryVisit& v) {
    const auto x = f(to_trajectory(v));
    if (e.mean.empty()) e.mean.assign(x.size(), 0.0);
    double mx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      e.mean[i] += v.probability * x[i];
      mx = std::max(mx, std::abs(x[i]));
    }
    e.abs_sum += v.probability * mx;
    ++e.terms;
  });
  return e;
}

using test::max_abs;
using test::max_abs_diff;

AgentModels tiny_models(int n, int S = 3, int A = 2, int H = 4) {
  AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(
        test::random_tiny_mdp(300 + static_cast<std::uint64_t>(i), {.S = S, .A = A, .H = H, .gamma = 0.9}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  return m;
}

using test::ring_W;

// ---------------------------------------------------------------------------------------------
// 1. Entropy regularization
// ---------------------------------------------------------------------------------------------

TEST(BaselinesEntropy, ExactEntropyGradientMatchesCentralDifferences) {
  // Independent check of the DP (frozen-entropy MDP + pathwise term): central differences of
  // G(theta) computed by the same DP's value only. Step h = cbrt(eps) max(|theta_k|, 1).
  // G <= H log A = 4 log 2 ~ 2.8; its third derivatives in theta are sums over <= H steps of
  // products of <= 3 softmax derivatives (each <= 1) times entropies (<= log A), bounded by
  // ~ H^3 log A (3 derivatives of a product over H steps) times G's size: we take 4^3 * 2.8 * 10.
  const auto m = tiny_models(1).mdps[0];
  const auto th = test::random_theta(7, 6);
  const auto ex = exact_entropy_regularized(m, tabular::tabular_softmax(3, 2, th), 0.0);
  const double G_scale = 4 * std::log(2.0);
  for (std::size_t k = 0; k < th.size(); ++k) {
    const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(std::abs(th[k]), 1.0);
    auto tp = th, tm = th;
    tp[k] += h;
    tm[k] -= h;
    const double fd = (exact_entropy_regularized(m, tabular::tabular_softmax(3, 2, tp), 0.0).entropy -
                       exact_entropy_regularized(m, tabular::tabular_softmax(3, 2, tm), 0.0).entropy) /
                      (tp[k] - tm[k]);
    const double tol = tol::central_difference(G_scale, 64 * G_scale * 10) * std::max(std::abs(th[k]), 1.0);
    EXPECT_NEAR(ex.entropy_gradient[k], fd, tol) << "k " << k;
  }
  // The DP's G against enumeration: G = E[sum_h gamma^h Ent(s^h)].
  const auto p = tabular::tabular_softmax(3, 2, th);
  const auto tab = tabular::policy_table(p);
  const auto G = expectation(m, p, [&](const Trajectory& tau) {
    double e = 0, disc = 1;
    for (std::size_t h = 0; h < tau.actions.size(); ++h, disc *= m.gamma())
      e += disc * policy_entropy(tab, tau.states[h]);
    return std::vector<double>{e};
  });
  // DP: H sweeps of S A terms of size <= log A: sum_bound(H S A, H log A) ~ 1e-14, plus enumeration.
  EXPECT_NEAR(G.mean[0], ex.entropy, G.bound() + tol::sum_bound(4 * 3 * 2 * 4, G_scale));
}

TEST(BaselinesEntropy, RegularizedEstimatorIsUnbiasedByEnumeration) {
  const auto m = tiny_models(1).mdps[0];
  const auto p = tabular::tabular_softmax(3, 2, test::random_theta(8, 6));
  const double lambda = 0.3, b = 0.4;
  const auto ex = exact_entropy_regularized(m, p, lambda);
  const auto E = expectation(
      m, p, [&](const Trajectory& tau) { return entropy_regularized_gradient(tau, p, m.gamma(), b, lambda); });
  // Enumeration bound (derived from the visited terms) plus the DP's own rounding: the gradient is
  // a sum over H S A terms of size <= H (|r| + lambda log A) ~ 6, sum_bound(2 * 24, 6 * 24).
  const double tol = E.bound() + tol::sum_bound(48, 6.0 * 24);
  EXPECT_LT(max_abs_diff(E.mean, ex.regularized_gradient), tol);
  // The entropy part alone, too.
  const auto Eg = expectation(m, p, [&](const Trajectory& tau) { return entropy_bonus_gradient(tau, p, m.gamma()); });
  EXPECT_LT(max_abs_diff(Eg.mean, ex.entropy_gradient), Eg.bound() + tol::sum_bound(48, 6.0 * 24));
  // Negative control: dropping the pathwise term sum_h gamma^h grad Ent(s^h) (score-function part
  // only) is biased by far more than the tolerance (observed ~1e-1).
  const auto tabp = tabular::policy_table(p);
  const auto biased = expectation(m, p, [&](const Trajectory& tau) {
    auto g = reinforce_gradient(tau, p, m.gamma(), b);
    double e = 0, disc = 1;
    std::vector<double> S(6, 0.0);
    for (std::size_t h = 0; h < tau.actions.size(); ++h, disc *= m.gamma()) {
      e += disc * policy_entropy(tabp, tau.states[h]);
      const auto sc = p.score(tau.states[h], tau.actions[h]);
      for (std::size_t k = 0; k < 6; ++k) S[k] += sc[k];
    }
    for (std::size_t k = 0; k < 6; ++k) g[k] += lambda * S[k] * e;
    return g;
  });
  EXPECT_GT(max_abs_diff(biased.mean, ex.regularized_gradient), 1e3 * tol);
}

TEST(BaselinesEntropy, DecentralizedRunReplaysByHand) {
  // theta_i^{t+1} = sum_j W_ij theta_j^t + eta g_i^t with agent i's stream derive_seed(seed, i):
  // the replay performs the same floating-point operations, so it is bit-identical.
  const int n = 3;
  const auto m = tiny_models(n);
  const InProcessCommunicator comm(ring_W(n));
  EntropyPgOptions o;
  o.iterations = 6;
  o.step_size = 0.2;
  o.entropy_weight = 0.1;
  o.batch_size = 2;
  o.seed = 5;
  const std::vector<double> theta0 = test::random_theta(3, 6);
  const auto res = run_entropy_regularized_pg(m, comm, theta0, o);
  ASSERT_EQ(res.records.size(), 7u);
  std::vector<Rng> rng;
  for (int i = 0; i < n; ++i) rng.emplace_back(derive_seed(5, static_cast<std::uint64_t>(i)));
  Eigen::MatrixXd Theta(6, n);
  for (int i = 0; i < n; ++i) Theta.col(i) = Eigen::Map<const Eigen::VectorXd>(theta0.data(), 6);
  for (int t = 0; t <= o.iterations; ++t) {
    Eigen::MatrixXd G(6, n);
    for (int i = 0; i < n; ++i) {
      const auto& mdp = m.mdps[static_cast<std::size_t>(i)];
      const auto p = tabular::tabular_softmax(3, 2, std::vector<double>(Theta.col(i).data(), Theta.col(i).data() + 6));
      const auto tab = tabular::policy_table(p);
      std::vector<double> g(6, 0.0);
      for (int b = 0; b < o.batch_size; ++b) {
        const auto gb = entropy_regularized_gradient(sample_trajectory(mdp, tab, rng[static_cast<std::size_t>(i)]), p,
                                                     mdp.gamma(), 0.0, o.entropy_weight);
        for (std::size_t k = 0; k < 6; ++k) g[k] += gb[k] / o.batch_size;
      }
      G.col(i) = Eigen::Map<const Eigen::VectorXd>(g.data(), 6);
    }
    Eigen::MatrixXd next = Theta;
    comm.mix(next);
    next += o.step_size * G;
    EXPECT_EQ(res.records[static_cast<std::size_t>(t)].direction_norm2, G.squaredNorm()) << "t " << t;
    Theta = next;
  }
  EXPECT_EQ(res.theta_final, Theta);
  for (const auto& r : res.records) {
    EXPECT_TRUE(std::isnan(r.tracking_error));
    EXPECT_TRUE(std::isnan(r.omega_mean));
    EXPECT_TRUE(std::isfinite(r.estimator_error));
    // thetabar^{t+1} = thetabar^t + eta gbar^t needs 1^T W = 1^T; rounding of n-term mixes of
    // |theta| <~ 10 entries: n u 10 per step, we allow 64 n u 10.
    EXPECT_LT(r.mean_update_identity_residual, 64 * n * kU * 10);
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Centralized exact PG / NPG on a one-state bandit
// ---------------------------------------------------------------------------------------------

// S = 1, H = 1, rewards r_a (deterministic, back to state 0): V = pi.r, grad V = pi o (r - pi.r),
// F = diag pi - pi pi^T (c_0 = d_0(0) = 1), and F (r - rbar 1) = pi o r - pi (pi.r) = grad V with
// r - rbar 1 orthogonal to ker F = span{1}, so F^+ grad V = r - rbar 1 exactly: NPG's logits move
// on the straight line theta^0 + t eta (r - rbar 1), independent of pi.
const std::vector<double> kBanditR = {0.3, -0.5, 0.9, 0.1};
AgentModels bandit() {
  tabular::MdpBuilder b(1, 4, "bandit");
  for (int a = 0; a < 4; ++a) b.add(0, a, 0, 1.0, kBanditR[static_cast<std::size_t>(a)]);
  AgentModels m;
  m.mdps.push_back(b.initial_distribution({1.0}).gamma(0.9).horizon(1).build());
  m.parametrization = tabular::SoftmaxParametrization::tabular(1, 4);
  return m;
}
std::vector<double> softmax(const Eigen::VectorXd& th) {
  std::vector<double> p(static_cast<std::size_t>(th.size()));
  const double mx = th.maxCoeff();
  double s = 0;
  for (std::size_t a = 0; a < p.size(); ++a) s += (p[a] = std::exp(th(static_cast<Eigen::Index>(a)) - mx));
  for (auto& x : p) x /= s;
  return p;
}

TEST(BaselinesCentralized, BanditNpgLogitsMoveLinearlyAndPgFollowsClosedForm) {
  const auto m = bandit();
  const std::vector<double> theta0 = {0.2, -0.4, 0.1, 0.5};
  const double rbar = (0.3 - 0.5 + 0.9 + 0.1) / 4;
  RunControl ctl;
  ctl.keep_iterates = true;
  CentralizedExactOptions o;
  o.method = CentralizedMethod::NaturalPolicyGradient;
  o.preconditioner.kind = PreconditionerKind::FisherPseudoInverse;
  o.step_size = 0.1;
  o.iterations = 20;
  const auto npg = run_centralized_exact(m, theta0, o, ctl);
  ASSERT_EQ(npg.theta_history.size(), 21u);
  // Error per step: the closed-form pinv (P diag(1/p) P y) divides the gradient's rounding
  // (<= 8 u max|y|, max|y| <= 2 max|r| = 1.8) by min p, so <= 8 u 1.8 kappa with kappa =
  // max p / min p (<= e^{range of theta} <= e^{2 + 20 * 0.1 * 1.4 * 2}; computed below), times
  // eta, plus u |theta| for the update; accumulated over t steps.
  double kappa = 1;
  for (const auto& th : npg.theta_history) {
    const auto p = softmax(th.col(0));
    kappa = std::max(kappa, *std::max_element(p.begin(), p.end()) / *std::min_element(p.begin(), p.end()));
  }
  double worst = 0;
  for (int t = 0; t <= o.iterations; ++t) {
    const auto& th = npg.theta_history[static_cast<std::size_t>(t)];
    const double tol = (t + 1) * (o.step_size * 4 * 8 * kU * 1.8 * kappa + 8 * kU * 10);
    for (int a = 0; a < 4; ++a) {
      const double expected =
          theta0[static_cast<std::size_t>(a)] + t * o.step_size * (kBanditR[static_cast<std::size_t>(a)] - rbar);
      EXPECT_NEAR(th(a, 0), expected, tol) << "t " << t << " a " << a;
      worst = std::max(worst, std::abs(th(a, 0) - expected));
    }
    EXPECT_EQ(npg.records[static_cast<std::size_t>(t)].consensus_error, 0.0);
    EXPECT_TRUE(std::isnan(npg.records[static_cast<std::size_t>(t)].tracking_error));
  }
  // The value increases monotonically along the line (r - rbar moves mass to the best arm).
  for (std::size_t t = 1; t < npg.records.size(); ++t)
    EXPECT_GT(npg.records[t].value_at_mean, npg.records[t - 1].value_at_mean);
  // Negative control: the damped Fisher (F + 1e-2 I)^{-1} is not F^+: the line is left by
  // O(eps / min p) ~ 1e-2 per step, far more than the tolerance (~1e-13).
  o.preconditioner.kind = PreconditionerKind::FisherDamped;
  const auto damped = run_centralized_exact(m, theta0, o, ctl);
  double off = 0;
  for (int a = 0; a < 4; ++a)
    off = std::max(
        off, std::abs(damped.theta_final(a, 0) - (theta0[static_cast<std::size_t>(a)] +
                                                  21 * o.step_size * (kBanditR[static_cast<std::size_t>(a)] - rbar))));
  EXPECT_GT(off, 1e-4);
  // PG: theta^{t+1} - theta^t = eta pi^t o (r - pi^t . r), with pi^t by hand; the exact gradient
  // and the hand formula each carry <= 8 u * 1.8 per entry, so |difference| <= eta 16 u 1.8 + u |theta|.
  o.method = CentralizedMethod::PolicyGradient;
  const auto pg = run_centralized_exact(m, theta0, o, ctl);
  double max_change = 0;
  for (int t = 0; t <= o.iterations; ++t) {
    const Eigen::VectorXd th = pg.theta_history[static_cast<std::size_t>(t)].col(0);
    const Eigen::VectorXd next = t < o.iterations
                                     ? Eigen::VectorXd(pg.theta_history[static_cast<std::size_t>(t) + 1].col(0))
                                     : Eigen::VectorXd(pg.theta_final.col(0));
    const auto p = softmax(th);
    double pr = 0;
    for (int a = 0; a < 4; ++a) pr += p[static_cast<std::size_t>(a)] * kBanditR[static_cast<std::size_t>(a)];
    for (int a = 0; a < 4; ++a) {
      const double step = o.step_size * p[static_cast<std::size_t>(a)] * (kBanditR[static_cast<std::size_t>(a)] - pr);
      EXPECT_NEAR(next(a) - th(a), step, o.step_size * 16 * kU * 1.8 + 4 * kU * 10) << "t " << t;
      if (t > 0) {
        // Negative control for linearity: PG's increments change with pi.
        const Eigen::VectorXd first = pg.theta_history[1].col(0) - pg.theta_history[0].col(0);
        max_change = std::max(max_change, std::abs((next(a) - th(a)) - first(a)));
      }
    }
  }
  EXPECT_GT(max_change, 1e-4);
}

void check_mean_fisher_system(const AgentModels& m, std::uint64_t theta_seed) {
  const std::size_t d = static_cast<std::size_t>(m.parametrization->num_params());
  const auto theta0 = test::random_theta(theta_seed, d);
  const SoftmaxPolicy<double> p(m.parametrization, theta0);
  const double n = static_cast<double>(m.mdps.size());
  std::vector<double> gbar(d, 0.0);
  for (const auto& mdp : m.mdps) {
    const auto g = tabular::policy_gradient(mdp, p);
    for (std::size_t k = 0; k < d; ++k) gbar[k] += g[k] / n;
  }
  CentralizedExactOptions o;
  o.iterations = 0;
  o.step_size = 0.5;
  o.method = CentralizedMethod::PolicyGradient;
  const auto pg = run_centralized_exact(m, theta0, o);
  // theta^1 = theta^0 + eta gbar: one rounding of |theta| <= 1.5 plus the gradients' summation order.
  for (std::size_t k = 0; k < d; ++k)
    EXPECT_NEAR(pg.theta_final(static_cast<Eigen::Index>(k), 0), theta0[k] + 0.5 * gbar[k], 8 * kU * 4);
  // NPG (damped, eps = the default damping): d solves ((1/n) sum_i F_i + eps I) d = gbar. Residual of a
  // backward-stable solve: <= c d u (||F|| + eps) ||d|| with ||F|| <= 1/2 (tabular) or <= 1
  // (product: the sum of the agents' blocks); c = 64.
  o.method = CentralizedMethod::NaturalPolicyGradient;
  const auto npg = run_centralized_exact(m, theta0, o);
  std::vector<double> dir(d);
  for (std::size_t k = 0; k < d; ++k) dir[k] = (npg.theta_final(static_cast<Eigen::Index>(k), 0) - theta0[k]) / 0.5;
  std::vector<double> res(d, 0.0);
  for (const auto& mdp : m.mdps) {
    const auto Fd = tabular::fisher_information_horizon_averaged(mdp, p).apply(dir);
    for (std::size_t k = 0; k < d; ++k) res[k] += Fd[k] / n;
  }
  for (std::size_t k = 0; k < d; ++k) res[k] += o.preconditioner.damping * dir[k] - gbar[k];
  // dir was recovered from theta differences: that adds u |theta| / eta ~ 4u/0.5 per entry, times ||F|| + eps.
  const double tol =
      64 * static_cast<double>(d) * kU * (1 + o.preconditioner.damping) * max_abs(dir) + 8 * kU * 4 / 0.5;
  EXPECT_LT(max_abs(res), tol);
  // Negative control: one agent's Fisher alone does not solve the mean system.
  std::vector<double> res1(d);
  const auto F0d = tabular::fisher_information_horizon_averaged(m.mdps[0], p).apply(dir);
  for (std::size_t k = 0; k < d; ++k) res1[k] = F0d[k] + 1e-2 * dir[k] - gbar[k];
  EXPECT_GT(max_abs(res1), 1e3 * tol);
}

TEST(BaselinesCentralized, MultiAgentDirectionSolvesMeanFisherSystem) {
  // Tabular softmax (closed-form solve with the mean occupancy) and the product policy of
  // collaborative RL (block-averaged Fisher, small dense solves).
  check_mean_fisher_system(tiny_models(3), 4);
  auto prod = tiny_models(3, 3, 4, 3);
  prod.parametrization = tabular::SoftmaxParametrization::product(3, {2, 2});
  check_mean_fisher_system(prod, 5);
}

// ---------------------------------------------------------------------------------------------
// 3. SRVR-NPG
// ---------------------------------------------------------------------------------------------

TEST(BaselinesSrvr, ConditionalMeanRecursionIsExact) {
  // E[v^t | past] - grad V(theta^t) = v^{t-1} - grad V(theta^{t-1}) with B = 1, tau ~ p(.|theta^t):
  // E[g(tau|theta^t)] = grad V(theta^t) and E[omega g(tau|theta^{t-1})] = grad V(theta^{t-1}).
  const auto m = tiny_models(1).mdps[0];
  const auto prev = tabular::tabular_softmax(3, 2, test::random_theta(11, 6));
  const auto cur = tabular::tabular_softmax(3, 2, test::random_theta(12, 6));
  const std::vector<double> v_prev = {0.3, -1.2, 0.7, 0.05, -0.4, 2.0};
  const double b = 0.25;
  const auto gV = tabular::policy_gradient(m, cur), gV_prev = tabular::policy_gradient(m, prev);
  const auto E =
      expectation(m, cur, [&](const Trajectory& tau) { return srvr_estimate({tau}, v_prev, prev, cur, m.gamma(), b); });
  std::vector<double> lhs(6), rhs(6);
  for (std::size_t k = 0; k < 6; ++k) {
    lhs[k] = E.mean[k] - gV[k];
    rhs[k] = v_prev[k] - gV_prev[k];
  }
  // Enumeration bound (omega g terms included in abs_sum) plus the two exact gradients' rounding
  // (sum_bound over H S A terms of size <= H (1 + |b|) ~ 5 each).
  const double tol = E.bound() + 2 * tol::sum_bound(24, 5.0 * 24) + 4 * kU * max_abs(v_prev);
  EXPECT_LT(max_abs_diff(lhs, rhs), tol);
  // Negative control: dropping omega (v_prev + g(tau|theta^t) - g(tau|theta^{t-1})) is biased.
  const auto Eno = expectation(m, cur, [&](const Trajectory& tau) {
    auto v = v_prev;
    const auto gn = reinforce_gradient(tau, cur, m.gamma(), b), go = reinforce_gradient(tau, prev, m.gamma(), b);
    for (std::size_t k = 0; k < 6; ++k) v[k] += gn[k] - go[k];
    return v;
  });
  for (std::size_t k = 0; k < 6; ++k) lhs[k] = Eno.mean[k] - gV[k];
  EXPECT_GT(max_abs_diff(lhs, rhs), 1e3 * tol);
}

TEST(BaselinesSrvr, EpochStructureAndReplay) {
  // Replay the loop by hand with the same stream: epoch starts every m steps with N samples,
  // SARAH steps with B samples, d = H(F) v by the tabular closed form; bit-identical.
  const auto m = tiny_models(1);
  SrvrNpgOptions o;
  o.iterations = 7;
  o.epoch_length = 3;
  o.reference_batch = 4;
  o.minibatch = 2;
  o.step_size = 0.05;  // small enough that the policy stays stochastic (v is not ~0)
  o.seed = 9;
  const auto theta0 = test::random_theta(5, 6);
  const auto res = run_srvr_npg(m, theta0, o);
  ASSERT_EQ(res.records.size(), 8u);
  Rng rng(derive_seed(9, 0));
  const auto& mdp = m.mdps[0];
  std::vector<double> th = theta0, v;
  auto p_prev = tabular::tabular_softmax(3, 2, th);
  for (int t = 0; t <= o.iterations; ++t) {
    const auto p = tabular::tabular_softmax(3, 2, th);
    const auto tab = tabular::policy_table(p);
    if (t % 3 == 0) {
      v.assign(6, 0.0);
      for (int b = 0; b < 4; ++b) {
        const auto g = reinforce_gradient(sample_trajectory(mdp, tab, rng), p, mdp.gamma(), 0.0);
        for (std::size_t k = 0; k < 6; ++k) v[k] += g[k] / 4;
      }
      EXPECT_EQ(res.records[static_cast<std::size_t>(t)].omega_mean, 1.0);
    } else {
      std::vector<Trajectory> batch;
      for (int b = 0; b < 2; ++b) batch.push_back(sample_trajectory(mdp, tab, rng));
      v = srvr_estimate(batch, v, p_prev, p, mdp.gamma(), 0.0);
      EXPECT_NE(res.records[static_cast<std::size_t>(t)].omega_mean, 1.0);
    }
    const auto an = tabular::analyze(mdp, p, {true, false, false});
    const auto d = apply_preconditioner_tabular(tab, an.average_occupancy, v, o.preconditioner);
    double err = 0;
    for (std::size_t k = 0; k < 6; ++k) err += (v[k] - an.gradient[k]) * (v[k] - an.gradient[k]);
    // Same terms, different summation order (Eigen's squaredNorm): 6 terms, sum_bound(6, err).
    EXPECT_NEAR(res.records[static_cast<std::size_t>(t)].estimator_error, err, 2 * tol::sum_bound(6, err));
    EXPECT_TRUE(std::isnan(res.records[static_cast<std::size_t>(t)].tracking_error));
    p_prev = p;
    for (std::size_t k = 0; k < 6; ++k) th[k] += o.step_size * d[k];
  }
  for (int k = 0; k < 6; ++k) EXPECT_EQ(res.theta_final(k, 0), th[static_cast<std::size_t>(k)]);
  EXPECT_GT(res.records.back().estimator_error, 1e-6);  // the replay compares a non-trivial v
}

// ---------------------------------------------------------------------------------------------
// 4. PPO-clip
// ---------------------------------------------------------------------------------------------

struct PpoFixture {
  AgentModels m = tiny_models(1);
  SoftmaxPolicy<double> old_p = tabular::tabular_softmax(3, 2, test::random_theta(21, 6));
  std::vector<Trajectory> batch;
  PpoFixture() {
    Rng rng(77);
    const auto tab = tabular::policy_table(old_p);
    for (int k = 0; k < 5; ++k) batch.push_back(sample_trajectory(m.mdps[0], tab, rng));
  }
};

TEST(BaselinesPpo, SurrogateGradientAtOldPolicyIsReturnsToGoPgEstimate) {
  PpoFixture f;
  const double gamma = f.m.mdps[0].gamma();
  const auto samples = ppo_samples(f.batch, tabular::policy_table(f.old_p), gamma, PpoBaseline::BatchMean, 0.0);
  ASSERT_EQ(samples.size(), 20u);  // K H = 5 * 4
  const auto s = ppo_surrogate(samples, f.old_p, 0.2);
  // The PG estimate written independently: (1/(K H)) sum_{k,h} psi(s_h, a_h) (Ghat_h - b), with
  // Ghat_h = sum_{l >= h} gamma^{l-h} r_l and b the batch mean of Ghat.
  std::vector<double> Gs;
  std::vector<std::pair<int, int>> sa;
  for (const auto& tau : f.batch)
    for (std::size_t h = 0; h < 4; ++h) {
      double G = 0, disc = 1;
      for (std::size_t l = h; l < 4; ++l, disc *= gamma) G += disc * tau.rewards[l];
      Gs.push_back(G);
      sa.emplace_back(tau.states[h], tau.actions[h]);
    }
  double b = 0;
  for (double G : Gs) b += G / 20;
  std::vector<double> pg(6, 0.0);
  for (std::size_t j = 0; j < Gs.size(); ++j) {
    const auto sc = f.old_p.score(sa[j].first, sa[j].second);
    for (std::size_t k = 0; k < 6; ++k) pg[k] += sc[k] * (Gs[j] - b) / 20;
  }
  // 20 terms of size <= |psi| |A| <= 1 * 8 (|Ghat| <= H = 4): sum_bound(20, 160) ~ 2e-13, times 4
  // for the per-term rounding (the ratio exp(0) = 1 is exact).
  EXPECT_LT(max_abs_diff(s.gradient, pg), 4 * tol::sum_bound(20, 160));
  EXPECT_EQ(s.clipped, 0);
  // L(theta_old) = mean advantage = 0 with the batch-mean baseline (rounding of 20 terms of <= 8).
  EXPECT_NEAR(s.value, 0.0, 4 * tol::sum_bound(20, 160));
}

TEST(BaselinesPpo, SurrogateGradientMatchesCentralDifferencesAwayFromKinks) {
  // At a theta where some samples are clipped (both branches exercised), the surrogate is smooth
  // unless a ratio sits within the difference step of 1 +- eps; checked below. L's third
  // derivatives are <= max r |A| (products of <= 3 score terms, |psi| <= 1): ~ e^{2 max|delta|} 8.
  PpoFixture f;
  const double gamma = f.m.mdps[0].gamma();
  const auto samples = ppo_samples(f.batch, tabular::policy_table(f.old_p), gamma, PpoBaseline::Fixed, 0.5);
  auto th = f.old_p.theta();
  const auto delta = test::random_theta(22, 6, 0.4);
  for (std::size_t k = 0; k < 6; ++k) th[k] += delta[k];
  const auto s = ppo_surrogate(samples, tabular::tabular_softmax(3, 2, th), 0.2);
  ASSERT_GT(s.clipped, 0);
  ASSERT_LT(s.clipped, 20);
  const auto tab = tabular::policy_table(tabular::tabular_softmax(3, 2, th));
  for (const auto& x : samples) {
    const double r = std::exp(tab.log_pi_row(x.state)[x.action] - x.log_pi_old);
    ASSERT_GT(std::min(std::abs(r - 1.2), std::abs(r - 0.8)), 1e-3) << "a ratio near a kink";
  }
  for (std::size_t k = 0; k < 6; ++k) {
    const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(std::abs(th[k]), 1.0);
    auto tp = th, tm = th;
    tp[k] += h;
    tm[k] -= h;
    const double fd = (ppo_surrogate(samples, tabular::tabular_softmax(3, 2, tp), 0.2).value -
                       ppo_surrogate(samples, tabular::tabular_softmax(3, 2, tm), 0.2).value) /
                      (tp[k] - tm[k]);
    EXPECT_NEAR(s.gradient[k], fd,
                tol::central_difference(8 * std::exp(0.8), 8 * std::exp(0.8)) * std::max(std::abs(th[k]), 1.0))
        << k;
  }
}

TEST(BaselinesPpo, ClippingZeroesSamplesThatLeftTheIntervalInTheImprovingDirection) {
  // One-state bandit, A = 4, theta_old = 0 (pi_old = 1/4). theta raises arm 0's logit by 1:
  // pi(0) = e/(e+3) = 0.475, r_0 = 1.90 > 1.2, and the other arms' ratios 1/(e+3)*4 = 0.70 < 0.8.
  const auto old_tab = tabular::policy_table(tabular::tabular_softmax(1, 4, std::vector<double>(4, 0.0)));
  const auto th = tabular::tabular_softmax(1, 4, std::vector<double>{1.0, 0.0, 0.0, 0.0});
  const double lp = old_tab.log_pi_row(0)[0];
  // Improving direction: A > 0 with r > 1+eps, and A < 0 with r < 1-eps: zero gradient, counted.
  for (const PpoSample x : {PpoSample{0, 0, lp, +1.0}, PpoSample{0, 1, lp, -1.0}}) {
    const auto s = ppo_surrogate({x}, th, 0.2);
    EXPECT_EQ(s.clipped, 1);
    for (double gk : s.gradient) EXPECT_EQ(gk, 0.0);
  }
  // Negative controls: the same ratios with the other sign of A are not clipped (the min picks the
  // unclipped term), and their gradient is r A psi(s, a) (tolerance: a few roundings of size r|A| <= 2).
  for (const PpoSample x : {PpoSample{0, 0, lp, -1.0}, PpoSample{0, 1, lp, +1.0}}) {
    const auto s = ppo_surrogate({x}, th, 0.2);
    EXPECT_EQ(s.clipped, 0);
    const double r = std::exp(tabular::policy_table(th).log_pi_row(0)[x.action] - lp);
    const auto sc = th.score(0, x.action);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(s.gradient[k], r * x.advantage * sc[k], 8 * kU * 2);
    EXPECT_GT(max_abs(s.gradient), 0.1);
  }
}

TEST(BaselinesPpo, RunReplaysByHand) {
  const auto m = tiny_models(1);
  PpoOptions o;
  o.iterations = 4;
  o.epochs = 3;
  o.num_trajectories = 3;
  o.step_size = 0.5;
  o.seed = 13;
  const auto theta0 = test::random_theta(6, 6);
  const auto res = run_ppo_clip(m, theta0, o);
  Rng rng(derive_seed(13, 0));
  std::vector<double> th = theta0;
  for (int t = 0; t <= o.iterations; ++t) {
    const auto p = tabular::tabular_softmax(3, 2, th);
    const auto tab = tabular::policy_table(p);
    std::vector<Trajectory> batch;
    for (int k = 0; k < 3; ++k) batch.push_back(sample_trajectory(m.mdps[0], tab, rng));
    const auto samples = ppo_samples(batch, tab, m.mdps[0].gamma(), PpoBaseline::BatchMean, 0.0);
    for (int e = 0; e < 3; ++e) {
      const auto s = ppo_surrogate(samples, tabular::tabular_softmax(3, 2, th), o.clip);
      for (std::size_t k = 0; k < 6; ++k) th[k] += o.step_size * s.gradient[k];
    }
    EXPECT_TRUE(std::isnan(res.records[static_cast<std::size_t>(t)].estimator_error));
  }
  for (int k = 0; k < 6; ++k) EXPECT_EQ(res.theta_final(k, 0), th[static_cast<std::size_t>(k)]);
}

// ---------------------------------------------------------------------------------------------
// Determinism and validation
// ---------------------------------------------------------------------------------------------

TEST(BaselinesDeterminism, SameSeedSameResultDifferentSeedDifferent) {
  const auto m3 = tiny_models(3), m1 = tiny_models(1);
  const InProcessCommunicator comm(ring_W(3));
  const auto theta0 = test::random_theta(1, 6);
  const auto ent = [&](std::uint64_t seed) {
    EntropyPgOptions o;
    o.iterations = 5;
    o.step_size = 0.1;
    o.seed = seed;
    return run_entropy_regularized_pg(m3, comm, theta0, o).theta_final;
  };
  const auto srvr = [&](std::uint64_t seed) {
    SrvrNpgOptions o;
    o.iterations = 5;
    o.epoch_length = 2;
    o.step_size = 0.1;
    o.seed = seed;
    return run_srvr_npg(m1, theta0, o).theta_final;
  };
  const auto ppo = [&](std::uint64_t seed) {
    PpoOptions o;
    o.iterations = 3;
    o.seed = seed;
    return run_ppo_clip(m1, theta0, o).theta_final;
  };
  EXPECT_EQ(ent(1), ent(1));
  EXPECT_NE(ent(1), ent(2));
  EXPECT_EQ(srvr(1), srvr(1));
  EXPECT_NE(srvr(1), srvr(2));
  EXPECT_EQ(ppo(1), ppo(1));
  EXPECT_NE(ppo(1), ppo(2));
}

template <class F>
void expect_invalid(F f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no InvalidInput for " << field;
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(BaselinesValidation, BadOptionsAndModelsThrowNamingTheField) {
  EntropyPgOptions e;
  e.entropy_weight = -1;
  expect_invalid([&] { validate(e, 2); }, "entropy-weight (lambda)");
  e = {};
  e.step_size = 0;
  expect_invalid([&] { validate(e, 2); }, "step-size (eta)");
  CentralizedExactOptions c;
  c.iterations = -1;
  expect_invalid([&] { validate(c); }, "iterations (T)");
  SrvrNpgOptions s;
  s.epoch_length = 0;
  expect_invalid([&] { validate(s); }, "epoch-length (m)");
  s = {};
  s.preconditioner.damping = -1;
  expect_invalid([&] { validate(s); }, "damping");
  PpoOptions p;
  p.clip = 1.5;
  expect_invalid([&] { validate(p); }, "ppo-clip (eps)");
  p = {};
  p.epochs = 0;
  expect_invalid([&] { validate(p); }, "ppo-epochs (E)");
  // Single-agent algorithms refuse n != 1; theta0 of the wrong size is refused.
  const auto m2 = tiny_models(2);
  expect_invalid([&] { run_srvr_npg(m2, std::vector<double>(6, 0.0), {}); }, "agents");
  expect_invalid([&] { run_ppo_clip(tiny_models(1), std::vector<double>(5, 0.0), {}); }, "theta0");
  // Valid defaults pass.
  EXPECT_NO_THROW(validate(EntropyPgOptions{}, 1));
  EXPECT_NO_THROW(validate(CentralizedExactOptions{}));
  EXPECT_NO_THROW(validate(SrvrNpgOptions{}));
  EXPECT_NO_THROW(validate(PpoOptions{}));
}

}  // namespace
}  // namespace mdnpg::core
