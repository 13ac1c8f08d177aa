// The `conditions` experiment (verify/src/experiments_conditions.cpp): the experiments' settings
// against the conditions of Theorem `main result` and Corollary `corollary`. eta_max of the
// multi-task ring is recomputed here from the printed formula with every constant derived by
// hand (rho of the ring (I + A)/3 in closed form, G = 2, M = 1/2, mu_F = eps, R read off the
// rewards), sharing no code with proofs_checks::paper_constants. Negative control of the other
// direction: a setting built inside every condition makes all six hold, and the boundary cases
// (eta = eta_max, beta = 1/n) fail the strict inequalities.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "../../verify/src/experiments_parts.hpp"
#include "mdnpg/core/graph.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/verify/experiments.hpp"
#include "support/common.hpp"

namespace mdnpg::verify {
namespace {
using experiments_internal::condition_checks;
using experiments_internal::ConditionCase;
using experiments_internal::Setting;
using proofs_checks::Verdict;

Setting multitask_ring() {
  Setting s;
  s.key = "multitask/paper-ring";
  const auto mt = tabular::gridworld_multitask(tabular::RewardScale::Paper);
  s.models.mdps = mt.tasks();
  s.models.parametrization = mt.parametrization();
  s.W = experiments_internal::paper_w("paper-ring", 5);
  return s;
}

ExperimentResult run_conditions() {
  ExperimentOptions o;
  o.seeds = 1;
  o.iterations = 3;
  ExperimentRunner runner(o);
  return runner.run("conditions");
}

TEST(ExperimentConditions, EtaMaxOfTheRingAgreesWithThePrintedFormulaFromHandDerivedConstants) {
  const auto s = multitask_ring();
  const double eps = 0.1, eta = 0.0003;
  const auto r = condition_checks({"multitask ring", "MDNPG", &s, eta, 0.2, 1, 100, eps, true});
  ASSERT_EQ(r.size(), 6u);
  // By hand: rho of the ring (I + A)/3 on 5 agents, 1/3 + (2/3) cos(2 pi/5); G = 2 (one softmax
  // block), M = 1/2, kappa_F = G/eps, R = max |r| over the five tasks, b = 0, W_omega = 0.
  const double rho = 1.0 / 3 + 2.0 / 3 * std::cos(2 * std::numbers::pi / 5);
  double R = 0;
  int H = 0;
  double gamma = 0;
  for (const auto& m : s.models.mdps) {
    const auto rr = m.reward_range();
    R = std::max({R, std::abs(rr.min), std::abs(rr.max)});
    H = std::max(H, m.horizon());
    gamma = std::max(gamma, m.gamma());
  }
  const double G = 2, M = 0.5, kappa = G / eps;
  const double L = R * H * (M + H * G) / (1 - gamma), Lg = H * M * R / (1 - gamma),
               Cg = H * std::sqrt(G) * R / (1 - gamma), Comega2 = H * (2 * H * G + M);
  const double Phi2 = Lg * Lg + Cg * Cg * Comega2;
  const double g = 1 - rho * rho;
  const double eta_max = eps * g * g * g / (kappa * std::sqrt(1632000 * (L * L + Phi2)));
  // About 30 rounded operations on both routes, each with relative error u: 64 u relative.
  EXPECT_NEAR(r[0].rhs, eta_max, 64 * test::kU * eta_max);
  EXPECT_EQ(r[0].lhs, eta);
  EXPECT_EQ(r[0].verdict, Verdict::Fails);  // the paper's eta is ~1e10 times eta_max
  EXPECT_GT(r[0].ratio, 1e9);
  EXPECT_EQ(r[2].verdict, Verdict::Fails) << "beta = 0.2 = 1/n is outside beta < 1/n";
  EXPECT_EQ(r[5].verdict, Verdict::Fails) << "a sampled Fisher is not the F of def fim";
}

TEST(ExperimentConditions, NegativeControlASettingInsideEveryConditionMeetsAllSix) {
  const auto s = multitask_ring();
  const double eps = 0.1;
  core::MdnpgOptions o;
  o.preconditioner.kind = core::PreconditionerKind::FisherDamped;
  o.preconditioner.damping = eps;
  const auto k = proofs_checks::theorem_constants_given_W_omega(
      proofs_checks::paper_constants(s.models, Eigen::MatrixXd(s.W), o), 0.0);
  // eta = eta_max/2 gives beta_min(eta) = 1/(4n) (beta_min(eta_max) = 1/n), so beta = 0.1 lies in
  // [beta_min, 1/n); T = T_min and the Corollary's B at it.
  const double eta = 0.5 * k.eta_max;
  const double T = std::ceil(k.corollary_T_min);
  const int B = static_cast<int>(std::ceil(std::cbrt(T) / std::cbrt(25.0)));
  const auto inside = condition_checks({"control", "inside", &s, eta, 0.1, B, T, eps, false});
  for (const auto& x : inside) EXPECT_EQ(x.verdict, Verdict::Holds) << x.label << ": " << x.lhs << " vs " << x.rhs;
  // The strict conditions at their boundary.
  const auto edge = condition_checks({"control", "edge", &s, k.eta_max, 0.2, B, T, eps, false});
  EXPECT_EQ(edge[0].verdict, Verdict::Fails) << "eta = eta_max is outside eta < eta_max";
  EXPECT_EQ(edge[2].verdict, Verdict::Fails) << "beta = 1/n is outside beta < 1/n";
}

TEST(ExperimentConditions, TheExperimentTablesOneRowPerSettingAndSixStatementsEach) {
  const auto r = run_conditions();
  ASSERT_TRUE(r.document.is_array());
  ASSERT_EQ(r.document.size(), 2u);
  const auto& settings = r.document[0].at("rows");
  const auto& statements = r.document[1].at("rows");
  ASSERT_GE(settings.size(), 13u);  // 3 topologies x 2 eta, the beta sweep, two single-agent, coop
  EXPECT_EQ(statements.size(), 6 * settings.size());
  int fails = 0;
  for (const auto& row : statements) {
    const std::string v = row.at(6).get<std::string>();
    EXPECT_TRUE(v == "holds" || v == "fails") << v;
    fails += v == "fails";
  }
  EXPECT_GT(fails, 0);
  EXPECT_NE(r.summary.find("conditions:"), std::string::npos);
}

}  // namespace
}  // namespace mdnpg::verify
