// An example of a user's own property test with the installed generators (mdnpg::testing,
// lib/include/mdnpg/testing/generators.hpp): a lemma a user might state about the exact value,
// and one about mixing matrices, checked over generated models, policies and W with shrinking.
// The negative control is a false lemma, which RapidCheck must refute and shrink to a smallest
// counterexample. (The Python twin: tests/python/test_user_lemma_example.py.)
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "mdnpg/core/graph/analysis.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/testing/generators.hpp"

namespace mdnpg {
namespace {

using testing::gen_mdp;
using testing::gen_mixing_matrix;
using testing::gen_policy;

/// The user's lemma: |V_H(theta)| <= max|r| sum_{h < H} gamma^h for every model and policy.
/// Tolerance: V is a sum of at most H S A S products of numbers <= max|r| (relative rounding
/// <= 2 H S A S u); 1e-12 (max|r| H) covers it for the sizes generated (H S A S <= 240).
RC_GTEST_PROP(UserLemmaExample, ValueIsBoundedByTheDiscountedRewardBound, (const tabular::TabularMdp& m)) {
  const auto pi = *gen_policy(m.num_states(), m.num_actions());
  const auto rr = m.reward_range();
  const double rmax = std::max(std::abs(rr.min), std::abs(rr.max));
  double bound = 0;
  for (int h = 0; h < m.horizon(); ++h) bound += std::pow(m.gamma(), h) * rmax;
  const double V = tabular::value(m, pi);
  RC_ASSERT(std::abs(V) <= bound + 1e-12 * (rmax * m.horizon() + 1));
}

/// The user's lemma about W: a doubly stochastic W on a connected graph has rho(W) < 1
/// (Assumption `assumption 6`). Margin 1e-9: for n <= 8 and these schemes 1 - rho is at least
/// about 1e-2 (a path of 8 agents), while the SVD's error is about 16 n u = 3e-14.
RC_GTEST_PROP(UserLemmaExample, ConnectedDoublyStochasticWContracts, ()) {
  const Eigen::MatrixXd W = *gen_mixing_matrix({.min_agents = 2, .max_agents = 8, .connected = true});
  const double rho = graph::rho_dense(W);
  RC_ASSERT(rho < 1.0 - 1e-9);
}

/// Negative control: a false lemma ("V_H(theta) >= 0 for every model") is refuted, and the
/// counterexample shrinks to one state and one action (RapidCheck's shrinking of the generators).
TEST(UserLemmaExample, AFalseLemmaIsRefutedAndShrunk) {
  int smallest_states = 1000;
  const bool holds = rc::check("false lemma: V >= 0", [&](const tabular::TabularMdp& m) {
    const auto pi = *gen_policy(m.num_states(), m.num_actions());
    const double V = tabular::value(m, pi);
    if (V < 0) smallest_states = std::min(smallest_states, m.num_states());
    RC_ASSERT(V >= 0.0);
  });
  EXPECT_FALSE(holds);
  EXPECT_EQ(smallest_states, 1);  // the shrunk case: S = 1
}

}  // namespace
}  // namespace mdnpg
