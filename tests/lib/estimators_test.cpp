// The sampled estimators of lib/ against the exact layer: exact expectations by enumerating
// every trajectory (tabular::for_each_trajectory), so unbiasedness and the momentum recursion
// are checked as identities, not statistically; plus one statistical test
// of the sampler with a Markov-inequality tolerance computed from the exact variance.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/core/conditional_moments.hpp"
#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "support/models.hpp"
#include "support/enumeration.hpp"

namespace mdnpg::core {
namespace {
using tabular::SoftmaxPolicy;
using tabular::TrajectoryVisit;

using test::to_trajectory;

/// E_{tau ~ p(.|theta)}[f(tau)] exactly.
template <class F>
std::vector<double> exact_mean(const tabular::TabularMdp& m, const SoftmaxPolicy<double>& theta, F f) {
  std::vector<double> acc;
  tabular::for_each_trajectory(m, theta, [&](const TrajectoryVisit& v) {
    const auto x = f(to_trajectory(v));
    if (acc.empty()) acc.assign(x.size(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) acc[i] += v.probability * x[i];
  });
  return acc;
}

double dist(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

struct Fixture {
  tabular::TabularMdp m = test::random_tiny_mdp(21, {.S = 3, .A = 2, .H = 4, .gamma = 0.9});
  SoftmaxPolicy<double> old_theta = tabular::tabular_softmax(3, 2, test::random_theta(1, 6));
  SoftmaxPolicy<double> new_theta = tabular::tabular_softmax(3, 2, test::random_theta(2, 6));
  // Enumeration sums <= 3888 terms of size <= ||S|| |R - b| omega <= (4 sqrt2)(4 + 1) e^{4*3*2};
  // in practice the terms are O(10); sum_bound(3900, 10 * 3888) ~ 2e-8 would be the worst case,
  // and the observed agreement is ~1e-15. We use 1e-11 (mollified), far below the bias (>1e-2).
  double tol = 1e-11;
};

TEST(EstimatorsTest, ImportanceWeightedGradientIsUnbiasedAndTheUnweightedOneIsNot) {
  Fixture f;
  const double b = 0.4;
  const auto gV_old = tabular::policy_gradient(f.m, f.old_theta);
  const auto weighted = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
    auto g = reinforce_gradient(tau, f.old_theta, f.m.gamma(), b);
    const double w = std::exp(log_importance_weight(tau, f.old_theta, f.new_theta));
    for (auto& x : g) x *= w;
    return g;
  });
  EXPECT_LT(test::max_mollified_error(weighted, gV_old), f.tol);
  // Without omega, g(tau | theta^{t-1}) with tau ~ p(theta^t) is biased.
  const auto unweighted = exact_mean(
      f.m, f.new_theta, [&](const Trajectory& tau) { return reinforce_gradient(tau, f.old_theta, f.m.gamma(), b); });
  EXPECT_GT(dist(unweighted, gV_old), 1e-3);
  // Negative control: the swapped ratio p(new)/p(old) is also biased.
  const auto swapped = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
    auto g = reinforce_gradient(tau, f.old_theta, f.m.gamma(), b);
    const double w = std::exp(log_importance_weight(tau, f.new_theta, f.old_theta));
    for (auto& x : g) x *= w;
    return g;
  });
  EXPECT_GT(dist(swapped, gV_old), 1e-3);
}

TEST(EstimatorsTest, ReinforceIsUnbiasedAndItsSecondMomentIsTheExactOne) {
  Fixture f;
  const auto gV = tabular::policy_gradient(f.m, f.new_theta);
  const auto mean = exact_mean(
      f.m, f.new_theta, [&](const Trajectory& tau) { return reinforce_gradient(tau, f.new_theta, f.m.gamma(), -1.0); });
  EXPECT_LT(test::max_mollified_error(mean, gV), f.tol);
  const auto m2 = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
    const auto g = reinforce_gradient(tau, f.new_theta, f.m.gamma(), -1.0);
    double s = 0;
    for (double x : g) s += x * x;
    return std::vector<double>{s};
  });
  EXPECT_LT(tol::mollified_relative_error(m2[0], tabular::reinforce_moments(f.m, f.new_theta, -1.0).second_moment),
            f.tol);
}

TEST(EstimatorsTest, MomentumEstimatorSatisfiesTheConditionalMeanRecursion) {
  // E[v^{t+1} | F_t] - grad V(theta^{t+1}) = (1 - beta)(v^t - grad V(theta^t)) ,
  // for an arbitrary F_t-measurable v^t.
  Fixture f;
  const std::vector<double> v_t = test::random_theta(9, 6, 3.0);
  const auto gV_t = tabular::policy_gradient(f.m, f.old_theta);
  const auto gV_t1 = tabular::policy_gradient(f.m, f.new_theta);
  for (double beta : {0.0, 0.3, 1.0}) {
    const auto Ev = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
      return momentum_estimate(tau, v_t, f.old_theta, f.new_theta, f.m.gamma(), 0.2, beta);
    });
    std::vector<double> lhs(6), rhs(6);
    for (std::size_t k = 0; k < 6; ++k) {
      lhs[k] = Ev[k] - gV_t1[k];
      rhs[k] = (1 - beta) * (v_t[k] - gV_t[k]);
    }
    EXPECT_LT(test::max_mollified_error(lhs, rhs), f.tol) << "beta " << beta;
    // Negative control: clipping omega (the released code's option) breaks the recursion.
    if (beta < 1) {
      ImportanceWeightOptions clip{.clip = 1.0};
      const auto Ec = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
        return momentum_estimate(tau, v_t, f.old_theta, f.new_theta, f.m.gamma(), 0.2, beta, clip);
      });
      std::vector<double> lc(6);
      for (std::size_t k = 0; k < 6; ++k) lc[k] = Ec[k] - gV_t1[k];
      EXPECT_GT(dist(lc, rhs), 1e-4) << "beta " << beta;
    }
  }
}

TEST(EstimatorsTest, SampledFisherIsUnbiased) {
  // E[(1/H) sum_h psi psi^T] = F of `def fim`, exactly by enumeration.
  Fixture f;
  const auto F = tabular::fisher_information_horizon_averaged(f.m, f.new_theta).to_dense();
  const auto EF =
      exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) { return sampled_fisher(tau, f.new_theta).to_dense(); });
  EXPECT_LT(test::max_mollified_error(EF, F), f.tol);
  // One trajectory is not the expectation (negative control).
  Rng rng(1);
  const auto one =
      sampled_fisher(sample_trajectory(f.m, tabular::policy_table(f.new_theta), rng), f.new_theta).to_dense();
  EXPECT_GT(test::max_mollified_error(one, F), 1e-3);
}

TEST(EstimatorsTest, SampledMeanConvergesToTheExactGradient) {
  // ||mean of N samples - grad V||^2 has expectation Var/N (Var exact from the moment DP); by
  // Markov's inequality it exceeds Var/(N delta) with probability <= delta = 1e-4. The seed is
  // fixed, so the test is deterministic; the bound says how lucky a failure would have to be.
  Fixture f;
  const auto pi = tabular::policy_table(f.new_theta);
  const auto mom = tabular::reinforce_moments(f.m, f.new_theta, 0.0);
  Rng rng(12345);
  const int N = 20000;
  std::vector<double> mean(6, 0.0);
  for (int n = 0; n < N; ++n) {
    const auto g = reinforce_gradient(sample_trajectory(f.m, pi, rng), f.new_theta, f.m.gamma(), 0.0);
    for (std::size_t k = 0; k < 6; ++k) mean[k] += g[k] / N;
  }
  const double err2 = std::pow(dist(mean, mom.mean), 2);
  EXPECT_LT(err2, mom.variance / (N * 1e-4)) << "seed 12345";
  EXPECT_GT(err2, 0.0);
}

TEST(EstimatorsTest, SamplingIsBitReproducibleFromTheSeed) {
  Fixture f;
  const auto pi = tabular::policy_table(f.new_theta);
  Rng a(7), b(7), c(8);
  const auto ta = sample_trajectory(f.m, pi, a), tb = sample_trajectory(f.m, pi, b);
  EXPECT_EQ(ta.states, tb.states);
  EXPECT_EQ(ta.actions, tb.actions);
  bool differs = false;
  for (int i = 0; i < 20 && !differs; ++i)
    differs = sample_trajectory(f.m, pi, c).states != sample_trajectory(f.m, pi, a).states;
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace mdnpg::core

namespace mdnpg::core {
namespace {

TEST(ConditionalMomentsTest, MomentumMomentsEqualEnumeration) {
  Fixture f;
  const std::vector<double> v_t = test::random_theta(19, 6, 2.0);
  const double beta = 0.35, b = 0.1;
  const auto cm = momentum_conditional_moments(f.m, f.old_theta, f.new_theta, v_t, beta, b);
  const auto Ev = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
    return momentum_estimate(tau, v_t, f.old_theta, f.new_theta, f.m.gamma(), b, beta);
  });
  EXPECT_LT(test::max_mollified_error(cm.mean, Ev), f.tol);
  const auto gV = tabular::policy_gradient(f.m, f.new_theta);
  const auto second = exact_mean(f.m, f.new_theta, [&](const Trajectory& tau) {
    const auto v = momentum_estimate(tau, v_t, f.old_theta, f.new_theta, f.m.gamma(), b, beta);
    double c = 0, inc = 0, er = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      c += (v[k] - Ev[k]) * (v[k] - Ev[k]);
      inc += (v[k] - v_t[k]) * (v[k] - v_t[k]);
      er += (v[k] - gV[k]) * (v[k] - gV[k]);
    }
    return std::vector<double>{c, inc, er};
  });
  // Second moments reach omega^2 |g|^2 ~ 1e3 here: compare relatively at 1e-10.
  EXPECT_LT(std::abs(cm.trace_covariance - second[0]) / second[0], 1e-10);
  EXPECT_LT(std::abs(cm.expected_increment2 - second[1]) / second[1], 1e-10);
  EXPECT_LT(std::abs(cm.expected_error2 - second[2]) / second[2], 1e-10);
  // Negative control: a wrong beta in the moments no longer matches.
  const auto wrong = momentum_conditional_moments(f.m, f.old_theta, f.new_theta, v_t, 0.5, b);
  EXPECT_GT(std::abs(wrong.trace_covariance - second[0]) / second[0], 1e-3);
}

TEST(ConditionalMomentsTest, MixedConsensusErrorEqualsEnumerationOfIndependentAgents) {
  // u_i takes two values with probability 1/2 each, independently: enumerate the 2^n outcomes.
  const int n = 3, d = 2;
  Eigen::MatrixXd W(n, n);
  W << 0.5, 0.25, 0.25, 0.25, 0.5, 0.25, 0.25, 0.25, 0.5;
  Eigen::MatrixXd C = Eigen::MatrixXd::Random(d, n), lo = Eigen::MatrixXd::Random(d, n),
                  hi = Eigen::MatrixXd::Random(d, n);
  const Eigen::MatrixXd M = 0.5 * (lo + hi);
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i) s[static_cast<std::size_t>(i)] = 0.25 * (hi.col(i) - lo.col(i)).squaredNorm();
  const Eigen::MatrixXd Wc = W - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  double exact = 0;
  for (int mask = 0; mask < (1 << n); ++mask) {
    Eigen::MatrixXd U(d, n);
    for (int i = 0; i < n; ++i) U.col(i) = ((mask >> i) & 1) ? hi.col(i) : lo.col(i);
    exact += ((C + U) * Wc.transpose()).squaredNorm() / (1 << n);
  }
  EXPECT_NEAR(expected_mixed_consensus_error(W, C, M, s), exact, 1e-14);
  // Negative control: dropping the covariance term (treating u as its mean) underestimates.
  EXPECT_GT(exact - ((C + M) * Wc.transpose()).squaredNorm(), 1e-3);
}

}  // namespace
}  // namespace mdnpg::core
