// The exact calculus against independent routes: central finite differences of the value,
// brute-force enumeration of trajectories (a second implementation sharing only the policy's
// log-probabilities and scores), and the 113-bit evaluation of the same formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "support/models.hpp"
#include "support/common.hpp"

namespace mdnpg::tabular {
namespace {
using test::kU;
using test::max_mollified_error;
using test::random_theta;
using test::random_tiny_mdp;
using test::TinySpec;

std::vector<double> dense(const BlockFisher<double>& F) { return F.to_dense(); }

TEST(ExactTest, GradientMatchesCentralDifferences) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto m = random_tiny_mdp(seed, {.S = 4, .A = 3, .H = 5, .gamma = 0.95});
    const auto theta = random_theta(seed, 12);
    const auto g = policy_gradient(m, tabular_softmax(4, 3, theta));
    for (std::size_t k = 0; k < theta.size(); ++k) {
      const double h = std::cbrt(2 * kU) * std::max(1.0, std::abs(theta[k]));
      auto tp = theta, tm = theta;
      tp[k] += h;
      tm[k] -= h;
      const double fd = (value(m, tabular_softmax(4, 3, tp)) - value(m, tabular_softmax(4, 3, tm))) / (2 * h);
      // |V| <= H rmax = 5 and the third derivative of V along a coordinate is bounded by
      // H^3 rmax (each softmax derivative factor <= 1 per visited step, three of them), so
      // tol::central_difference(5, 5^3 * 1) ~ 3e-9; the tolerance doubles it.
      EXPECT_NEAR(g[k], fd, 2 * tol::central_difference(5.0, 125.0)) << "seed " << seed << " k " << k;
    }
  }
}

TEST(ExactTest, DynamicProgrammesEqualEnumeration) {
  for (std::uint64_t seed = 11; seed <= 20; ++seed) {
    const TinySpec sp{
        .S = 3, .A = 2, .H = 4, .gamma = seed % 3 == 0 ? 1.0 : 0.8, .reward_on_next_state = seed % 2 == 0};
    const auto m = random_tiny_mdp(seed, sp);
    const auto pol = tabular_softmax(3, 2, random_theta(seed, 6));
    const auto other = tabular_softmax(3, 2, random_theta(seed + 100, 6));
    const double b = 0.3 * static_cast<double>(seed % 4);
    EnumerationRequest req;
    req.baseline = b;
    req.omega_powers = {1.0, 2.0, 3.0};
    const auto en = enumerate_trajectories(m, pol, req, &other);
    ASSERT_GT(en.trajectories, 0);
    ASSERT_LE(en.trajectories, trajectory_count_bound(m));  // zero-probability branches pruned
    // Every quantity is a sum of at most N = 3888 trajectory terms, each a product of at most
    // 2H + 1 = 9 rounded factors; with |R| <= H = 4 (rewards in [-1, 1]), |psi| <= sqrt 2 per
    // step and |b| <= 1, each term is bounded by (H sqrt2)^2 (H + 1)^2 ~ 800 and the total
    // rounding by tol::sum_bound(N + 9, 800) ~ 4e-10 in absolute terms. Both sides are O(1):
    // the mollified relative error is below 1e-9 with room.
    const double tol_abs = tol::sum_bound(3888 + 9, 800.0);
    const auto an = analyze(m, pol);
    EXPECT_LT(tol::mollified_relative_error(an.value, en.value), tol_abs) << seed;
    for (int h = 0; h <= m.horizon(); ++h)
      EXPECT_LT(max_mollified_error(an.state_distributions[static_cast<std::size_t>(h)],
                                    en.state_distributions[static_cast<std::size_t>(h)]),
                tol_abs);
    EXPECT_LT(max_mollified_error(an.gradient, en.reinforce_mean), tol_abs) << "E[g] = grad V for b = " << b;
    EXPECT_LT(max_mollified_error(dense(an.fisher), en.fisher_horizon_averaged), tol_abs);
    const auto mom = reinforce_moments(m, pol, b);
    EXPECT_LT(max_mollified_error(mom.mean, en.reinforce_mean), tol_abs);
    EXPECT_LT(tol::mollified_relative_error(mom.second_moment, en.reinforce_second_moment), tol_abs);
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_LT(tol::mollified_relative_error(importance_weight_moment(m, pol, other, req.omega_powers[k]),
                                              en.omega_moments[k]),
                tol_abs * 10)  // omega^3 terms reach (max pi ratio)^{3H}: 10x the budget
          << "k " << req.omega_powers[k];
    EXPECT_LT(tol::mollified_relative_error(trajectory_kl(m, pol, other), en.kl_to_other), tol_abs);
    EXPECT_LT(std::abs(en.total_probability - 1.0), tol::sum_bound(3888 + 9, 1.0));
  }
}

TEST(ExactTest, FisherIsSymmetricPsdAndCrossTermsVanish) {
  const auto m = random_tiny_mdp(7, {.S = 3, .A = 3, .H = 3});
  const auto pol = tabular_softmax(3, 3, random_theta(7, 9, 3.0));
  const auto F = dense(fisher_information_horizon_averaged(m, pol));
  const std::size_t d = 9;
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = 0; j < d; ++j) EXPECT_EQ(F[i * d + j], F[j * d + i]);  // built symmetric: exact
  // PSD: x^T F x >= -(d u ||F||) for random x (the rounding of the quadratic form).
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x(d);
    for (auto& v : x) v = rng.normal();
    double q = 0, nx = 0;
    for (std::size_t i = 0; i < d; ++i) {
      nx += x[i] * x[i];
      for (std::size_t j = 0; j < d; ++j) q += x[i] * F[i * d + j] * x[j];
    }
    EXPECT_GE(q, -static_cast<double>(d * d) * kU * nx);
  }
  // eq. `fim 2`: E[S S^T] = E[sum_h psi psi^T] = H F (the cross terms vanish in expectation).
  const auto en = enumerate_trajectories(m, pol);
  for (std::size_t i = 0; i < d * d; ++i)
    EXPECT_NEAR(en.fisher_trajectory[i], 3.0 * F[i], tol::sum_bound(27 * 27 * 3 + 7, 2.0 * 9)) << i;
}

TEST(ExactTest, ImportanceWeightHasMeanOneAndVarianceZeroAtEqualParameters) {
  const auto m = random_tiny_mdp(8, {.S = 4, .A = 3, .H = 6});
  const auto p = tabular_softmax(4, 3, random_theta(1, 12));
  const auto q = tabular_softmax(4, 3, random_theta(2, 12));
  // E[omega] = 1 exactly in exact arithmetic; DP rounding over H steps of sums of S A terms:
  // sum_bound(H (S A + 1), E[omega]) with E[omega] = 1.
  EXPECT_NEAR(importance_weight_moment(m, p, q, 1.0), 1.0, tol::sum_bound(6 * 13, 1.0));
  EXPECT_NEAR(importance_weight_moment(m, p, p, 2.0), 1.0, tol::sum_bound(6 * 13, 1.0));
  EXPECT_GT(importance_weight_moment(m, p, q, 2.0), 1.0);  // Var(omega) > 0 for p != q
  EXPECT_NEAR(trajectory_kl(m, p, p), 0.0, 1e-15);
  EXPECT_GT(trajectory_kl(m, p, q), 0.0);
}

TEST(ExactTest, ImportanceWeightMomentBeyondDoubleRangeIsInfinityNotNaN) {
  // One state, H = 1: E_p[(q/p)^2] = sum_a q_a^2 / p_a with p = softmax(1000, -1000), q uniform:
  // 0.25 / p_0 + 0.25 / p_1 = 0.25 (1 + e^-2000) + 0.25 (1 + e^2000), e^2000 ~ 10^868.6.
  tabular::MdpBuilder b(1, 2, "bandit");
  b.add(0, 0, 0, 1.0, 0.0).add(0, 1, 0, 1.0, 0.0);
  const auto m = b.initial_distribution({1.0}).gamma(0.9).horizon(1).build();
  const auto p = tabular_softmax<double>(1, 2, {1000.0, -1000.0}), q = tabular_softmax<double>(1, 2, {0.0, 0.0});
  const double w2 = importance_weight_moment(m, p, q, 2.0);
  EXPECT_TRUE(std::isinf(w2) && w2 > 0) << w2;
  // In 113-bit arithmetic (exponent range 2^16383) the same moment is finite: log of it is
  // 2000 + log 0.25 up to the relative size e^-2000 of the other terms.
  const auto pq = tabular_softmax<Quad>(1, 2, {Quad(1000), Quad(-1000)}),
             qq = tabular_softmax<Quad>(1, 2, {Quad(0), Quad(0)});
  const Quad w2q = importance_weight_moment(m, pq, qq, 2.0);
  EXPECT_NEAR(to_double(log(w2q)), 2000.0 + std::log(0.25), 1e-12);
  // Negative control: at equal parameters the weight is 1 and its second moment 1.
  EXPECT_NEAR(importance_weight_moment(m, p, p, 2.0), 1.0, 4 * kU);
}

TEST(ExactTest, ReinforceMeanIsTheGradientForAnyBaseline) {
  const auto m = random_tiny_mdp(9, {.S = 5, .A = 3, .H = 7, .gamma = 0.9});
  const auto pol = tabular_softmax(5, 3, random_theta(9, 15));
  const auto g = policy_gradient(m, pol);
  double prev_var = -1;
  for (double b : {-2.0, 0.0, 0.5, 3.0}) {
    const auto mom = reinforce_moments(m, pol, b);
    // Both are DP sums over H steps of S A branch terms of size <= H (|r| <= 1): rounding
    // sum_bound(H S A S, H) ~ 1e-12.
    EXPECT_LT(max_mollified_error(mom.mean, g), tol::sum_bound(7 * 5 * 3 * 5, 7.0)) << "b " << b;
    EXPECT_GT(mom.variance, 0.0);
    EXPECT_NE(mom.variance, prev_var);  // the baseline changes the variance, not the mean
    prev_var = mom.variance;
  }
}

TEST(ExactTest, DoubleAgreesWithQuadPrecision) {
  for (std::uint64_t seed = 30; seed < 34; ++seed) {
    const auto m = random_tiny_mdp(seed, {.S = 5, .A = 3, .H = 12, .gamma = 0.97});
    const auto th = random_theta(seed, 15, 4.0);
    const auto pd = tabular_softmax(5, 3, th);
    const auto pq = tabular_softmax(5, 3, std::vector<Quad>(th.begin(), th.end()));
    const auto ad = analyze(m, pd);
    const auto aq = analyze(m, pq);
    // The double DP does H = 12 sweeps of sums of S A branch <= 75 terms of size <= H: its
    // error is at most sum_bound(H * 75, H) ~ 1.2e-12; the quad reference is 2^-60 better.
    const double tol_v = tol::sum_bound(12 * 75, 12.0);
    EXPECT_LT(tol::mollified_relative_error(ad.value, to_double(aq.value)), tol_v);
    std::vector<double> gq, Fq;
    for (const auto& x : aq.gradient) gq.push_back(to_double(x));
    for (const auto& x : aq.fisher.to_dense()) Fq.push_back(to_double(x));
    EXPECT_LT(max_mollified_error(ad.gradient, gq), tol_v);
    EXPECT_LT(max_mollified_error(ad.fisher.to_dense(), Fq), tol_v);
    const auto md = reinforce_moments(m, pd, 0.5);
    const auto mq = reinforce_moments(m, pq, 0.5);
    // The second moment is O(H^4) = 2e4: relative comparison with the same budget.
    EXPECT_LT(std::abs(md.second_moment - to_double(mq.second_moment)) / to_double(mq.second_moment), tol_v);
    const auto pl = tabular_softmax(5, 3, std::vector<long double>(th.begin(), th.end()));
    EXPECT_LT(tol::mollified_relative_error(static_cast<double>(value(m, pl)), to_double(aq.value)), tol_v);
  }
}

TEST(ExactTest, HessianByDualNumbersEqualsEnumerationAndDifferencesOfTheGradient) {
  const auto m = random_tiny_mdp(41, {.S = 3, .A = 2, .H = 4, .gamma = 0.9});
  const auto th = random_theta(41, 6);
  const auto pol = tabular_softmax(3, 2, th);
  const auto Hd = value_hessian(m, pol);
  EnumerationRequest req;
  req.hessian = true;
  const auto en = enumerate_trajectories(m, pol, req);
  // Enumeration: sums of N = 3888 terms of size <= |R| (||S||^2 + ||Hess||) <= 4 (8 + 4) ~ 50.
  EXPECT_LT(max_mollified_error(Hd, en.hessian), tol::sum_bound(3888 + 9, 50.0));
  const std::size_t d = 6;
  for (std::size_t k = 0; k < d; ++k) {
    const double h = std::cbrt(2 * kU);
    auto tp = th, tm = th;
    tp[k] += h;
    tm[k] -= h;
    const auto gp = policy_gradient(m, tabular_softmax(3, 2, tp));
    const auto gm = policy_gradient(m, tabular_softmax(3, 2, tm));
    for (std::size_t i = 0; i < d; ++i)
      // central difference of the gradient: tol::central_difference(|grad| <= H, H^4) ~ 6e-9.
      EXPECT_NEAR(Hd[i * d + k], (gp[i] - gm[i]) / (2 * h), 2 * tol::central_difference(4.0, 256.0));
  }
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = 0; j < d; ++j) EXPECT_NEAR(Hd[i * d + j], Hd[j * d + i], 1e-13);  // symmetric
  // The 113-bit Hessian: the double one carries the rounding of H sweeps of S A branch-term sums
  // of size <= H^2 (second derivatives of V <= H^2 rmax): sum_bound(4 * 3 * 2 * 3 * 2, 16) ~ 1e-14.
  const auto Hq = value_hessian(m, tabular_softmax(3, 2, std::vector<Quad>(th.begin(), th.end())));
  std::vector<double> Hqd;
  for (const auto& x : Hq) Hqd.push_back(to_double(x));
  EXPECT_LT(max_mollified_error(Hd, Hqd), tol::sum_bound(4 * 3 * 2 * 3 * 2, 16.0));
}

TEST(ExactTest, ScoreProductMomentEqualsEnumeration) {
  // E[omega_x^k (R - b)^2 S_A . S_B] under p(theta), against a direct sum over all trajectories.
  const auto m = random_tiny_mdp(61, {.S = 3, .A = 2, .H = 4, .gamma = 0.9});
  const auto p = tabular_softmax(3, 2, random_theta(61, 6)), pa = tabular_softmax(3, 2, random_theta(62, 6));
  const auto pb = tabular_softmax(3, 2, random_theta(63, 6)), px = tabular_softmax(3, 2, random_theta(64, 6));
  for (double k : {0.0, 1.0, 2.0}) {
    const double b = 0.25;
    double direct = 0;
    for_each_trajectory(m, p, [&](const TrajectoryVisit& v) {
      std::vector<double> SA(6, 0.0), SB(6, 0.0);
      double R = 0, g = 1, lw = 0;
      std::vector<double> lp(2), lx(2);
      for (std::size_t h = 0; h < v.actions.size(); ++h) {
        const auto a = pa.score(v.states[h], v.actions[h]), bb = pb.score(v.states[h], v.actions[h]);
        for (std::size_t i = 0; i < 6; ++i) {
          SA[i] += a[i];
          SB[i] += bb[i];
        }
        R += g * v.rewards[h];
        g *= 0.9;
        p.log_probabilities(v.states[h], lp.data());
        px.log_probabilities(v.states[h], lx.data());
        lw += lx[static_cast<std::size_t>(v.actions[h])] - lp[static_cast<std::size_t>(v.actions[h])];
      }
      double dot = 0;
      for (std::size_t i = 0; i < 6; ++i) dot += SA[i] * SB[i];
      direct += v.probability * std::exp(k * lw) * (R - b) * (R - b) * dot;
    });
    // <= 3888 terms of size <= omega^2 (H + b)^2 ||S||^2 ~ e^{2 * 4 * 3} ... in practice O(100):
    // relative agreement 1e-12 (mollified) is the DP-vs-sum rounding with room.
    EXPECT_LT(tol::mollified_relative_error(score_product_moment(m, p, pa, pb, px, k, b), direct), 1e-12) << "k " << k;
  }
  // k = 0, A = B = theta is E||g||^2 of REINFORCE (reinforce_moments).
  EXPECT_LT(tol::mollified_relative_error(score_product_moment(m, p, p, p, p, 0.0, 0.3),
                                          reinforce_moments(m, p, 0.3).second_moment),
            1e-13);
}

TEST(ExactTest, DiscountedFisherIsTheDiscountedSumOfOccupancies) {
  const auto m = random_tiny_mdp(51, {.S = 4, .A = 2, .H = 3, .gamma = 0.7});
  const auto pol = tabular_softmax(4, 2, random_theta(51, 8));
  const auto dr = discounted_state_visitation(m, pol, 1e-15);
  double sum = 0;
  for (double x : dr) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-14);  // a distribution: the tail 1e-15 plus rounding
  // F_disc = (1/(1-gamma)) sum_s d_rho(s) Cov block; compare with the horizon-averaged Fisher of a
  // long horizon where the discounted weights are built by hand from state_distributions.
  const auto Fd = fisher_information_discounted(m, pol, 1e-15).to_dense();
  const auto dh = state_distributions(m.with_horizon(120), pol);
  std::vector<double> e(4, 0.0);
  double gp = 1;
  for (int h = 0; h < 120; ++h, gp *= 0.7)
    for (int s = 0; s < 4; ++s)
      e[static_cast<std::size_t>(s)] += gp * dh[static_cast<std::size_t>(h)][static_cast<std::size_t>(s)];
  // The truncated series (120 terms; tail 0.7^120/0.3 ~ 1e-18) equals the summed-to-tolerance one.
  for (int s = 0; s < 4; ++s) EXPECT_NEAR(dr[static_cast<std::size_t>(s)], 0.3 * e[static_cast<std::size_t>(s)], 1e-14);
  // And F_disc's block of state s is e_s (diag pi_s - pi_s pi_s^T) (eq. `discounted FIM`).
  const auto tab = policy_table(pol);
  for (int s = 0; s < 4; ++s)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const double pa = tab.pi_row(s)[a], pb = tab.pi_row(s)[b];
        const double expect = e[static_cast<std::size_t>(s)] * ((a == b ? pa : 0.0) - pa * pb);
        EXPECT_NEAR(Fd[static_cast<std::size_t>((s * 2 + a) * 8 + s * 2 + b)], expect, 1e-14);
      }
  EXPECT_THROW(fisher_information_discounted(m.with_gamma(1.0), pol), InvalidInput);  // needs gamma < 1
}

}  // namespace
}  // namespace mdnpg::tabular
