// The model group (model_checks.hpp) on fixed instances: each statement's verdict, and a
// negative control (a corrupted estimator, a swapped ratio, a wrong Fisher, a non-product policy,
// a row-stochastic-only W) that must make the check fail.
#include <gtest/gtest.h>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "support/graphs.hpp"

namespace mdnpg::proofs_checks {
namespace {

constexpr std::uint64_t kSeed = 11;

CheckSummary only(const std::vector<CheckResult>& res, const std::string& equation_prefix) {
  std::vector<CheckResult> sel;
  for (const auto& r : res)
    if (r.equation.rfind(equation_prefix, 0) == 0) sel.push_back(r);
  return summarize(sel);
}

TEST(ModelChecksTest, Grad2HoldsByFourRoutes) {
  const auto pts = tiny_points(kSeed, 3);
  const auto res = check_grad2(pts, {0.0, -2.0, 10.0}, reinforce_estimator(), "eq: grad2");
  const auto s = summarize(res);
  EXPECT_EQ(s.violations, 0) << s.worst.equation << " " << s.worst.witness << " lhs " << s.worst.lhs << " tol " << s.worst.tolerance;
  // every route was evaluated: FD per point, DP and enumeration per baseline
  EXPECT_EQ(only(res, "grad V (B4) = central").evaluated, 3);
  EXPECT_EQ(only(res, "E[g] (moment DP").evaluated, 9);
  EXPECT_EQ(only(res, "E[g] (enumeration").evaluated, 9);
}

TEST(ModelChecksTest, Grad2FailsForCorruptedEstimators) {
  const auto pts = tiny_points(kSeed, 2);
  // The return without gamma^h (gamma = 0.9 on these models).
  const GradientEstimator undiscounted = [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& p, double, double b) {
    return core::reinforce_gradient(tau, p, 1.0, b);
  };
  // The score with the wrong sign.
  const GradientEstimator flipped = [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& p, double g, double b) {
    auto v = core::reinforce_gradient(tau, p, g, b);
    for (auto& x : v) x = -x;
    return v;
  };
  for (const auto& est : {undiscounted, flipped}) {
    const auto s = only(check_grad2(pts, {0.0, 0.5}, est, "eq: grad2"), "E[g] (enumeration");
    EXPECT_EQ(s.violations, s.evaluated);
    EXPECT_GT(s.evaluated, 0);
  }
}

TEST(ModelChecksTest, ImportantSamplingHoldsAndTheUnweightedEstimatorIsBiased) {
  for (double step : {0.2, 2.0}) {
    const auto res = check_important_sampling(tiny_pairs(kSeed, 3, step), 0.5, paper_log_weight());
    const auto s = summarize(res);
    EXPECT_EQ(s.violations, 0) << s.worst.equation << " " << s.worst.witness;
    const auto bias = only(res, "||E_new[g(.|theta_old)]");
    EXPECT_EQ(bias.evaluated, 3);
    EXPECT_EQ(bias.violations, 0);
    EXPECT_GT(bias.worst.rhs, 1e3 * bias.worst.lhs);  // the bias is far from rounding level
  }
}

TEST(ModelChecksTest, ImportantSamplingFailsWithTheSwappedRatio) {
  const auto res = check_important_sampling(tiny_pairs(kSeed, 3, 0.5), 0.5, swapped_log_weight());
  EXPECT_EQ(only(res, "E_new[omega] = 1").violations, 3);
  EXPECT_EQ(only(res, "E_new[omega g").violations, 3);
  EXPECT_EQ(only(res, "Var(omega)").violations, 3);
}

TEST(ModelChecksTest, ImportantSamplingIsNotApplicableWithoutAStep) {
  const auto res = check_important_sampling(tiny_pairs(kSeed, 1, 0.0), 0.0, paper_log_weight());
  EXPECT_EQ(only(res, "||E_new[g(.|theta_old)]").worst.verdict, Verdict::NotApplicable);
}

TEST(ModelChecksTest, MomentumMeanRecursionHoldsAlongATinyRunAndFailsWithoutTheWeight) {
  const auto r = tiny_run(kSeed);
  const auto ok = summarize(check_momentum_mean(r, 6, paper_momentum_estimator()));
  EXPECT_EQ(ok.evaluated, 18);  // 6 steps x 3 agents
  EXPECT_EQ(ok.violations, 0) << ok.worst.witness << " lhs " << ok.worst.lhs << " tol " << ok.worst.tolerance;
  const auto bad = summarize(check_momentum_mean(r, 6, unweighted_momentum_estimator()));
  EXPECT_GT(bad.violations, 12);  // theta^{t+1} != theta^t at every step of this run
}

TEST(ModelChecksTest, NpgOptimizationQuadraticIsOffByOneHalf) {
  const auto res = check_npg_optimization(tiny_points(kSeed, 3), trajectory_fisher(), kSeed);
  const auto paper = only(res, "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((s u)");
  const auto taylor = only(res, "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((1/2)");
  EXPECT_EQ(paper.evaluated, 3);
  EXPECT_EQ(paper.violations, 3);  // the finding: KL ~ (1/2) delta^T F delta, not delta^T F delta
  EXPECT_NEAR(paper.worst.lhs, 0.5, 1e-5);
  EXPECT_EQ(taylor.violations, 0) << taylor.worst.witness;
  // negative control: the discounted Fisher in place of the trajectory one
  const auto wrong = only(check_npg_optimization(tiny_points(kSeed, 3), discounted_fisher(), kSeed), "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((1/2)");
  EXPECT_EQ(wrong.violations, 3);
}

TEST(ModelChecksTest, NpgRangeConditionHoldsAndFailsOffTheRange) {
  const auto pts = tiny_points(kSeed, 3);
  EXPECT_EQ(summarize(check_npg_range(pts, nullptr)).violations, 0);
  // e_{s=0} (x) 1_A is in the null space of the tabular Fisher (softmax shift invariance).
  const auto shift = [](const ModelPoint& p) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.theta.size()));
    v.head(p.mdp.num_actions()).setConstant(0.1);
    return v;
  };
  EXPECT_EQ(summarize(check_npg_range(pts, shift)).violations, 3);
}

}  // namespace
}  // namespace mdnpg::proofs_checks
