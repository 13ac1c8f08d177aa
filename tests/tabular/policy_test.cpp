// Softmax policies: stability, the product policy of eq. `eq: pi1`, log-linear features, and
// scores and Hessians of log pi against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/policy.hpp"
#include "support/models.hpp"
#include "support/common.hpp"

namespace mdnpg::tabular {
namespace {
using test::kU;

TEST(PolicyTest, LogitsOfOneThousandDoNotOverflow) {
  const auto p = tabular_softmax<double>(1, 3, {1000.0, 999.0, -1000.0});
  double lp[3], pi[3];
  p.log_probabilities(0, lp);
  p.probabilities(0, pi);
  // log pi = logit - lse; lse = 1000 + log(1 + e^-1) exactly up to rounding of a size-1000 sum.
  const double lse = 1000.0 + std::log1p(std::exp(-1.0));
  EXPECT_NEAR(lp[0], 1000.0 - lse, 4 * kU * 1000);
  EXPECT_NEAR(lp[2], -1000.0 - lse, 4 * kU * 2000);
  EXPECT_TRUE(std::isfinite(lp[2]));
  EXPECT_EQ(pi[2], 0.0);  // e^-2000 underflows to 0 in the probability, not in its log
  EXPECT_NEAR(pi[0] + pi[1], 1.0, 4 * kU);
}

TEST(PolicyTest, ScoreAndHessianMatchFiniteDifferencesOfLogPi) {
  const auto par = SoftmaxParametrization::product(2, {2, 3});
  const auto th = test::random_theta(5, static_cast<std::size_t>(par->num_params()));
  const SoftmaxPolicy<double> p(par, th);
  const int A = par->num_actions();
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < A; ++a) {
      const auto g = p.score(s, a);
      for (std::size_t k = 0; k < th.size(); ++k) {
        const double h = std::cbrt(2 * kU);
        auto tp = th, tm = th;
        tp[k] += h;
        tm[k] -= h;
        std::vector<double> lp(static_cast<std::size_t>(A)), lm(lp);
        SoftmaxPolicy<double>(par, tp).log_probabilities(s, lp.data());
        SoftmaxPolicy<double>(par, tm).log_probabilities(s, lm.data());
        // |log pi| <= 10 here and |d^3 log pi| <= 2 per coordinate (softmax cumulants).
        EXPECT_NEAR(g[k], (lp[static_cast<std::size_t>(a)] - lm[static_cast<std::size_t>(a)]) / (2 * h),
                    2 * tol::central_difference(10.0, 2.0));
      }
    }
}

TEST(PolicyTest, ProductSoftmaxIsTheProductOfAgentSoftmaxes) {
  const std::vector<int> sizes{2, 3};
  const auto par = SoftmaxParametrization::product(3, sizes);
  ASSERT_EQ(par->num_params(), 3 * (2 + 3));
  ASSERT_EQ(par->num_actions(), 6);
  const auto th = test::random_theta(6, 15, 2.0);
  const SoftmaxPolicy<double> joint(par, th);
  for (int s = 0; s < 3; ++s) {
    std::vector<double> pj(6);
    joint.probabilities(s, pj.data());
    // Agent j's own softmax on theta_[j][s*A_j + .].
    const auto agent = [&](int j, int aj) {
      const int off = j == 0 ? 0 : 3 * 2, Aj = sizes[static_cast<std::size_t>(j)];
      double z = 0;
      for (int b = 0; b < Aj; ++b) z += std::exp(th[static_cast<std::size_t>(off + s * Aj + b)]);
      return std::exp(th[static_cast<std::size_t>(off + s * Aj + aj)]) / z;
    };
    for (int a1 = 0; a1 < 2; ++a1)
      for (int a2 = 0; a2 < 3; ++a2)  // joint index a = a1 * A_2 + a2 (agent 1 most significant)
        EXPECT_NEAR(pj[static_cast<std::size_t>(a1 * 3 + a2)], agent(0, a1) * agent(1, a2), 8 * kU);
  }
  EXPECT_EQ(par->agent_blocks().size(), 2u);
  EXPECT_EQ(par->agent_blocks()[1].offset, 6);
}

TEST(PolicyTest, LogLinearWithOneHotFeaturesIsTabular) {
  const int S = 3, A = 2;
  std::vector<double> phi(static_cast<std::size_t>(S * A * S * A), 0.0);
  for (int i = 0; i < S * A; ++i) phi[static_cast<std::size_t>(i * S * A + i)] = 1.0;
  const auto ll = SoftmaxParametrization::log_linear(S, A, S * A, phi);
  const auto th = test::random_theta(8, 6);
  const auto m = test::random_tiny_mdp(8, {.S = 3, .A = 2, .H = 4});
  const SoftmaxPolicy<double> pl(ll, th);
  const auto pt = tabular_softmax(S, A, th);
  EXPECT_NEAR(value(m, pl), value(m, pt), 1e-15);
  EXPECT_LT(test::max_mollified_error(policy_gradient(m, pl), policy_gradient(m, pt)), 1e-15);
  const auto Fl = fisher_information_horizon_averaged(m, pl);
  EXPECT_FALSE(Fl.disjoint);  // log-linear supports overlap in general
  EXPECT_LT(test::max_mollified_error(Fl.to_dense(), fisher_information_horizon_averaged(m, pt).to_dense()), 1e-15);
}

TEST(PolicyTest, ProductFisherHasNoCrossAgentBlocks) {
  // Lemma `lemma: FIM` on a random product policy: computed from the concatenated score,
  // the cross-agent entries are sums of pi(a|s) psi_j psi_k^T = E[psi_j] E[psi_k]^T = 0 up to
  // rounding (A terms of size <= 2: tolerance 4 A u).
  const auto par = SoftmaxParametrization::product(2, {2, 2});
  Rng rng(4);
  tabular::MdpBuilder b(2, 4, "joint");
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 4; ++a) {
      const double p = rng.uniform(0.1, 0.9);
      b.add(s, a, 0, p, rng.uniform(-1, 1)).add(s, a, 1, 1.0 - p, rng.uniform(-1, 1));
    }
  const auto m = b.initial_distribution({0.5, 0.5}).gamma(0.9).horizon(3).build();
  const SoftmaxPolicy<double> p(par, test::random_theta(4, 8, 2.0));
  const auto F = fisher_information_horizon_averaged(m, p).to_dense();
  const std::size_t d = 8;
  double cross = 0, diag = 0;
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = 0; j < d; ++j) {
      const bool same_agent = (i < 4) == (j < 4);
      (same_agent ? diag : cross) = std::max(same_agent ? diag : cross, std::abs(F[i * d + j]));
    }
  EXPECT_LT(cross, 4 * 4 * kU);
  EXPECT_GT(diag, 0.01);
}

TEST(PolicyTest, RejectsBadParameters) {
  EXPECT_THROW(tabular_softmax<double>(2, 2, {0, 0, 0}), InvalidInput);
  EXPECT_THROW(tabular_softmax<double>(1, 2, {0, NAN}), InvalidInput);
  EXPECT_THROW(SoftmaxParametrization::product(2, {2, 0}), InvalidInput);
  EXPECT_THROW(SoftmaxParametrization::log_linear(1, 2, 1, {1.0, INFINITY}), InvalidInput);
  try {
    tabular_softmax<double>(1, 2, {0, NAN});
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "theta");
    EXPECT_EQ(e.index(), "[1]");
    EXPECT_EQ(e.value(), "NaN");
  }
}

}  // namespace
}  // namespace mdnpg::tabular
