// The first proof checks on real runs, each with a negative control: an input that breaks the
// statement's premise (or a wrong constant) must make it fail.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/path_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"
#include "support/agents.hpp"

namespace mdnpg::proofs_checks {
namespace {

using test::tiny_agent_models;

using test::ring_W;

RunInstance instance(const Eigen::MatrixXd& W, double eta = 0.05) {
  core::MdnpgOptions o;
  o.iterations = 12;
  o.step_size = eta;
  o.seed = 8;
  o.preconditioner.damping = 0.1;
  return make_run_instance(tiny_agent_models(static_cast<int>(W.rows())), W, o, test::random_theta(3, 6), "tiny ring");
}

TEST(ChecksTest, StatementsHoldOnAPaperConformingRun) {
  const auto r = instance(ring_W(5));
  const auto c = paper_constants(r);
  EXPECT_NEAR(c.rho, 1.0 / 3 + 2.0 / 3 * std::cos(2 * M_PI / 5), 1e-14);  // ring closed form (n = 5)
  EXPECT_EQ(c.G, 2.0);
  // B14 by hand for H = 4, gamma = 0.9, b = 0, G = 2, M = 1/2: L = R 4 (0.5 + 8)/0.1 = 340 R,
  // L_g = 4 (0.5) R / 0.1 = 20 R, C_g = 4 sqrt(2) R / 0.1; a few roundings: 1e-13 relative.
  const double R = c.R;
  EXPECT_GT(R, 0.0);
  EXPECT_NEAR(c.L, 340 * R, 1e-13 * 340 * R);
  EXPECT_NEAR(c.L_g, 20 * R, 1e-13 * 20 * R);
  EXPECT_NEAR(c.C_g, 40 * std::sqrt(2.0) * R, 1e-13 * 57 * R);
  EXPECT_GT(c.W_omega_path, 0.0);  // the iterates move, so omega is not identically 1
  EXPECT_NEAR(c.C_omega2, 4 * (16 + 0.5) * (c.W_omega_path + 1), 1e-13 * c.C_omega2);
  EXPECT_NEAR(c.Phi2, c.L_g * c.L_g + c.C_g * c.C_g * c.C_omega2, 1e-13 * c.Phi2);
  EXPECT_NEAR(c.kappa_F, 20.0, 1e-14);
  EXPECT_GT(c.nubar2_path, 0.0);
  EXPECT_LE(c.nubar2_path, c.nubar2_Cg);  // Var(g) <= E||g||^2 <= C_g^2
  for (const auto& res : {check_key_eq(r), check_average_tracking(r), check_eq_d(r, c), check_error_x(r, c),
                          check_error_x2(r, c), check_eig_of_h(r, c)}) {
    const auto s = summarize(res);
    EXPECT_EQ(s.violations, 0) << s.label << ": " << s.worst.witness << " lhs " << s.worst.lhs << " rhs "
                               << s.worst.rhs;
    EXPECT_GT(s.evaluated, 0);
  }
}

TEST(ChecksTest, KeyEqFailsWithoutRowStochasticW) {
  const auto r = instance(ring_W(5) * 1.05);  // W 1 = 1.05 * 1
  EXPECT_GT(summarize(check_key_eq(r)).violations, 0);
}

TEST(ChecksTest, AverageTrackingFailsWithARowStochasticOnlyW) {
  Eigen::MatrixXd W = ring_W(5);
  W.row(0) << 0.8, 0.2, 0, 0, 0;  // rows sum to 1, columns do not
  const auto r = instance(W);
  EXPECT_GT(summarize(check_average_tracking(r)).violations, 0);
  EXPECT_EQ(summarize(check_key_eq(r)).violations, 0);  // key eq needs only W 1 = 1
}

// The mean-update identity's tolerance is 8 n u max(|theta^{t+1}|, eta |d^t|): with d^t scaled
// to 1e-10 (the iterates rebuilt so the identity holds), a corruption of 1e-9 in theta^2 is 1e5
// times that tolerance and fails; a scale eta/|d| (mutation 08a4177c, * to /, survived without
// it) would have made the tolerance 1e-6 and hidden it.
TEST(ChecksTest, AverageTrackingSeesASmallCorruptionWhenTheDirectionIsSmall) {
  auto r = instance(ring_W(5));
  const double eta = r.options.step_size;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    r.states[k].d *= 1e-10;
    Eigen::MatrixXd& next = k + 1 < r.states.size() ? r.states[k + 1].theta : r.theta_final;
    next = r.states[k].theta + eta * r.states[k].d;
  }
  EXPECT_EQ(summarize(check_average_tracking(r)).violations, 0) << summarize(check_average_tracking(r)).worst.witness;
  r.states[2].theta(0, 0) += 1e-9;
  EXPECT_GT(summarize(check_average_tracking(r)).violations, 0);
}

TEST(ChecksTest, WrongConstantsMakeThePathwiseBoundsFail) {
  const auto r = instance(ring_W(5), 0.2);
  auto c = paper_constants(r);
  auto bad = c;
  bad.mu_F = 100 * c.mu_F;  // pretend H has a much smaller upper eigenvalue bound
  EXPECT_GT(summarize(check_eq_d(r, bad)).violations, 0);
  bad = c;
  bad.rho = 0.0;  // pretend the graph mixes perfectly
  EXPECT_GT(summarize(check_error_x2(r, bad)).violations, 0);
  bad = c;
  bad.G = 0.05;
  EXPECT_GT(summarize(check_eig_of_h(r, bad)).violations, 0);
  EXPECT_GT(summarize(check_fisher_norm_le_G(r, bad)).violations, 0);
  EXPECT_EQ(summarize(check_fisher_norm_le_G(r, c)).violations, 0);
}

// The proof of Lemma errorX step by step: every printed step follows on a paper-conforming run,
// and each step fails when the fact it uses is broken (a negative control per step family).
TEST(ChecksTest, ErrorXProofStepsFollowAndEachFailsWithoutItsFact) {
  const auto r = instance(ring_W(5), 0.2);
  const auto c = paper_constants(r);
  auto step = [&](const PaperConstants& k, const std::string& label) {
    std::vector<CheckResult> mine;
    for (const auto& x : check_error_x_steps(r, k))
      if (x.label == label) mine.push_back(x);
    return summarize(mine);
  };
  for (const auto& s : error_x_step_labels()) {
    const auto sum = step(c, s.label);
    EXPECT_GT(sum.evaluated, 0) << s.label;
    EXPECT_EQ(sum.violations, 0) << s.label << ": " << sum.worst.witness;
  }
  auto bad = c;
  bad.rho = 0.5 * c.rho;  // ||W - J/n|| understated: the operator-norm steps fail
  EXPECT_GT(step(bad, "eqErrorX: step norm").violations, 0);
  EXPECT_GT(step(bad, "eqErrorX2: step norm").violations, 0);
  bad = c;
  bad.G = 1.01 * c.mu_F;  // ||y|| <= G ||d|| needs G >= ||y_i|| / ||d_i||, up to lambda_max(F_i) + eps
  EXPECT_GT(step(bad, "eq d: step ||y|| <= G||d||").violations, 0);
  bad = c;
  bad.mu_F = 2 * c.mu_F;  // eig(H) <= 1/mu_F is false: ||H - cI|| exceeds (1/mu_F - 1/G)/2
  EXPECT_GT(step(bad, "eq d: step (a)").violations, 0);
  // rho = 1 exactly: gamma = (1-rho^2)/(2 rho^2) = 0 and 1/(1-rho^2) are undefined, so the Young
  // chain is one NotApplicable row, never a verdict (mutation 4a6f8e93, rho^2 < 1 to <= 1, survived
  // without it).
  bad = c;
  bad.rho = 1.0;
  for (const auto& x : check_error_x_steps(r, bad))
    if (x.label.rfind("eqErrorX: step", 0) == 0 && x.label != "eqErrorX: step update") {
      EXPECT_EQ(x.label, "eqErrorX: step (a)");
      EXPECT_EQ(x.verdict, Verdict::NotApplicable) << x.witness;
    }
}

// The proof of Lemma lemma tracking step by step: every printed step follows on a paper-conforming
// run; the steps that cannot fail are Structural, with their reason; each of the others fails when
// the fact it uses is broken (a negative control per step family).
TEST(ChecksTest, TrackingProofStepsFollowAndEachFailsWithoutItsFact) {
  const auto r = instance(ring_W(5), 0.2);
  const auto c = paper_constants(r);
  auto step = [&](const RunInstance& run, const PaperConstants& k, const std::string& label) {
    std::vector<CheckResult> mine;
    for (const auto& x : check_tracking_steps(run, k))
      if (x.label == label) mine.push_back(x);
    return mine;
  };
  for (const auto& s : tracking_step_labels()) {
    const auto res = step(r, c, s.label);
    const auto sum = summarize(res);
    EXPECT_GT(sum.evaluated, 0) << s.label;
    EXPECT_EQ(sum.violations, 0) << s.label << ": " << sum.worst.witness;
    const bool structural = !tracking_step_structural(s.label).empty();
    for (const auto& x : res) {
      if (x.verdict != Verdict::NotApplicable) {
        EXPECT_EQ(x.evidence == Evidence::Structural, structural) << s.label;
      }
    }
  }
  auto bad = c;
  bad.rho = 0.5 * c.rho;  // ||W - J/n|| understated: the operator-norm steps fail
  EXPECT_GT(summarize(step(r, bad, "eq Y1: step norm")).violations, 0);
  EXPECT_GT(summarize(step(r, bad, "eq Y2: step norm")).violations, 0);
  bad.rho = 0.0;  // "the graph mixes perfectly": eqErrorX2's bound drops to 0 and step (a) fails
  EXPECT_GT(summarize(step(r, bad, "diff theta: step (a)")).violations, 0);
  bad = c;
  bad.G = 0.5 * c.mu_F;  // G < mu_F: step (c)'s 3 G^2 rho^2/mu_F^2 + 3 <= 6 G^2/mu_F^2 fails
  EXPECT_GT(summarize(step(r, bad, "diff theta: step (c)")).violations, 0);
  bad = c;
  bad.rho = 1.2;  // rho > 1: (1+rho^2) rho^2 <= 2 fails
  EXPECT_GT(summarize(step(r, bad, "eq Y3: step rho < 1")).violations, 0);
  // A row-stochastic but not column-stochastic W: thetabar^t - thetabar^{t-1} != eta dbar^{t-1}.
  Eigen::MatrixXd Wr = ring_W(5);
  Wr.row(0) << 0.8, 0.2, 0, 0, 0;
  const auto rr = instance(Wr, 0.2);
  EXPECT_GT(summarize(step(rr, paper_constants(rr), "diff theta: step mean")).violations, 0);
  // A corrupted tracker (y^4 shifted): the update step fails at t = 3 and t = 4.
  auto rc = r;
  rc.states[3].y.array() += 0.5 * rc.states[3].y.cwiseAbs().maxCoeff() + 1.0;
  rc.states[3].y(0, 0) += 1.0;
  EXPECT_GE(summarize(step(rc, c, "eq Y2: step update")).violations, 1);
  auto r0 = r;
  r0.states[0].y(0, 1) += 1.0;  // y^1 != W v^0
  EXPECT_GT(summarize(step(r0, c, "eq Y1: step mixing")).violations, 0);
  // Error Y's coefficient step at an eta above the condition's: the run's-eta row is not applicable.
  bool na = false;
  for (const auto& x : step(instance(ring_W(5), 5.0), c, "Error Y: step coefficient"))
    na = na || x.verdict == Verdict::NotApplicable;
  EXPECT_TRUE(na);
}

// The steps on constants of the accumulated-error proofs: each holds and is Structural (it checks
// the printed arithmetic) on a paper-conforming run; each fails when a premise it uses is broken
// (beta > 1, kappa_F understated), and the two steps claimed below the step-size bound, evaluated
// at a run's eta above it, would fail there (their NotApplicable rows carry lhs > rhs).
TEST(ChecksTest, AccumulatedErrorStepsOnConstantsFollowAndFailWithoutTheirPremises) {
  const auto r = instance(ring_W(5), 0.2);
  const auto c = paper_constants(r);
  auto step = [&](const RunInstance& run, const PaperConstants& k, const std::string& label) {
    std::vector<CheckResult> mine;
    for (const auto& x : check_accumulated_error_steps(run, k))
      if (x.label == label) mine.push_back(x);
    return mine;
  };
  for (const auto& label : accumulated_error_step_labels()) {
    const auto res = step(r, c, label);
    ASSERT_FALSE(res.empty()) << label;
    EXPECT_EQ(summarize(res).violations, 0) << label << ": " << summarize(res).worst.witness;
    for (const auto& x : res) {
      if (x.verdict == Verdict::NotApplicable) {
        EXPECT_GT(x.lhs, x.rhs) << label;  // outside the bound: where the step could fail, it does
      } else {
        EXPECT_EQ(x.evidence, Evidence::Structural) << label;
        EXPECT_FALSE(x.evidence_note.empty()) << label;
      }
    }
  }
  auto big_beta = r;
  big_beta.options.momentum = 1.5;  // beta < 1 broken: 864 + 768 beta > 1632
  EXPECT_GT(summarize(step(big_beta, c, "error accumulated Y: step last")).violations, 0);
  auto bad = c;
  bad.kappa_F = 0.5 * c.kappa_F;  // kappa_F below G/mu_F: eq tmp1's coefficient step fails
  EXPECT_GT(summarize(step(r, bad, "eq tmp1: step coefficient")).violations, 0);
  bad.kappa_F = 2 * c.kappa_F;  // above it: Lemma 6a's b-coefficient exceeds 4 G^2 eta^2/(mu_F^2 (1-rho^2)^3)
  EXPECT_GT(summarize(step(r, bad, "accumulatedErrorX: step lemma6a constants")).violations, 0);
  bad = c;
  bad.rho = 1.0;  // 1/(1-rho^2) undefined: not applicable, never a verdict
  for (const auto& label : accumulated_error_step_labels())
    for (const auto& x : step(r, bad, label)) EXPECT_EQ(x.verdict, Verdict::NotApplicable) << label;
}

}  // namespace
}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {
namespace {

TEST(CheckResultTest, VerdictsAndRatios) {
  // One rounding a side on terms of size 1: rounding_tolerance(1, 1) = 2u.
  const double tol = rounding_tolerance(1, 1.0);
  EXPECT_EQ(tol, 2 * kUnitRoundoff);
  EXPECT_EQ(check_le("x", "", 0.5, 1.0, tol, "").verdict, Verdict::Holds);
  EXPECT_EQ(check_le("x", "", 1.0, 1.0, tol, "").verdict, Verdict::Tight);
  EXPECT_EQ(check_le("x", "", kTightRatio, 1.0, tol, "").verdict, Verdict::Tight);  // the named thresholds
  EXPECT_EQ(check_le("x", "", 0.999 * kTightRatio, 1.0, tol, "").verdict, Verdict::Holds);
  EXPECT_EQ(check_le("x", "", 0.5 / kVacuousFactor, 1.0, tol, "").verdict, Verdict::Vacuous);
  EXPECT_EQ(check_le("x", "", 2.0 / kVacuousFactor, 1.0, tol, "").verdict, Verdict::Holds);
  // an identity's score is |lhs - rhs| / tolerance (mutation 7be6b4c0 summed them)
  EXPECT_EQ(summarize({check_identity("x", "", 1.0, 1.0, 1.0, "")}).worst_ratio, 0.0);
  EXPECT_EQ(summarize({check_identity("x", "", 1.0, 0.5, 1.0, "")}).worst_ratio, 0.5);
  // the threshold itself: rhs = kVacuousFactor lhs exactly (1 and 1000) is vacuous (mutation 6cb4a9b9)
  EXPECT_EQ(check_le("x", "", 1.0, kVacuousFactor, 0.0, "").verdict, Verdict::Vacuous);
  EXPECT_EQ(check_le("x", "", 1e-4, 1.0, tol, "").verdict, Verdict::Vacuous);
  EXPECT_EQ(check_le("x", "", 1.1, 1.0, tol, "").verdict, Verdict::Fails);
  EXPECT_EQ(check_le("x", "", 1.0 + 4 * kUnitRoundoff, 1.0, tol, "").verdict, Verdict::Fails);  // beyond 2u
  EXPECT_EQ(check_le("x", "", NAN, 1.0, tol, "").verdict, Verdict::Fails);                      // NaN never passes
  EXPECT_THROW(check_le("x", "", 0.5, 1.0, -1, ""), std::invalid_argument);                     // no default tolerance
  const auto z = check_le("x", "", 1e-30, 0.0, 1e-20, "");  // both at rounding level
  EXPECT_EQ(z.ratio, 0.0);                                  // trivial: reported as holding, never as the worst ratio
  EXPECT_EQ(z.verdict, Verdict::Holds);
  EXPECT_EQ(check_identity("x", "", 1.0, 1.0 + 1e-16, 1e-15, "").verdict, Verdict::Holds);
  EXPECT_EQ(check_identity("x", "", 1.0, 1.0 + 1e-14, 1e-15, "").verdict, Verdict::Fails);
  EXPECT_EQ(check_identity("x", "", NAN, NAN, 1.0, "").verdict, Verdict::Fails);
}

}  // namespace
}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {
namespace {

TEST(CheckResultTest, MonteCarloComparisonUsesThePairedStudentInterval) {
  // Differences rhs - lhs = {1, 2, 3}: mean 2, s = 1. With 2 degrees of freedom the Student
  // quantile has the closed form t_p = (2p - 1) sqrt(2 / (4p(1-p))); p = 0.975 gives 4.30265...
  // Half-width t / sqrt(3); tolerance: a few ulps of Boost's quantile (~1e-15 relative).
  const double t = 0.95 * std::sqrt(2.0 / (4 * 0.975 * 0.025));
  const auto r = check_mean_le("m", "", {0, 0, 0}, {1, 2, 3}, "");
  EXPECT_EQ(r.samples, 3);
  EXPECT_NEAR(r.slack, 2.0, 1e-15);
  EXPECT_NEAR(r.ci_high - r.slack, t / std::sqrt(3.0), 1e-13);
  EXPECT_NEAR(r.slack - r.ci_low, t / std::sqrt(3.0), 1e-13);
  // 2 - 4.30/sqrt(3) = -0.48 < 0 < 4.48: three samples cannot confirm the inequality.
  EXPECT_EQ(r.verdict, Verdict::Inconclusive);
  // Negative controls: the whole interval below 0 fails; one straddling 0 is inconclusive (also
  // when the means violate it); one entirely above 0 holds.
  EXPECT_EQ(check_mean_le("m", "", {2, 2.1, 2.2}, {1, 1, 1}, "").verdict, Verdict::Fails);
  EXPECT_EQ(check_mean_le("m", "", {0.5, 1.5, 1.1}, {1, 1, 1}, "").verdict, Verdict::Inconclusive);
  EXPECT_EQ(check_mean_le("m", "", {0, 0, 0}, {1.9, 2, 2.1}, "").verdict, Verdict::Holds);
  EXPECT_EQ(check_mean_le("m", "", {NAN, 0}, {1, 1}, "").verdict, Verdict::Fails);
  EXPECT_EQ(check_mean_le("m", "", {0}, {1}, "").verdict, Verdict::NotApplicable);  // R < 2
}

TEST(CheckResultTest, ConditionsHoldOrFailExactly) {
  EXPECT_EQ(check_condition("c", "", 1.0, 1.0, "").verdict, Verdict::Holds);
  EXPECT_EQ(check_condition("c", "", std::nextafter(1.0, 2.0), 1.0, "").verdict, Verdict::Fails);
  EXPECT_EQ(check_condition("c", "", NAN, 1.0, "").verdict, Verdict::Fails);
}

// A statement's role from its label (suite.hpp): "... condition" at the end is a condition, a label
// with "outside" is informative, anything else is a claim of the paper. The boundary cases: the
// label "condition" itself (mutation f2ea7ae0, >= to >, survived without it), "conditions" and a
// label shorter than the suffix.
TEST(RegistryTest, RolesFollowTheLabelConvention) {
  auto role = [](const std::string& l) { return role_of(Statement{l, "", CheckKind::Arithmetic, nullptr}); };
  EXPECT_EQ(role("condition"), StatementRole::Condition);
  EXPECT_EQ(role("Error Y: step-size condition"), StatementRole::Condition);
  EXPECT_EQ(role("main result: conditions (global constants)"), StatementRole::Claim);
  EXPECT_EQ(role("eq Y1"), StatementRole::Claim);
  EXPECT_EQ(role("main result (outside its conditions)"), StatementRole::Informative);
  EXPECT_EQ(role("tmp 4 (outside its condition)"), StatementRole::Informative);
}

// The ensembles' seeds are the documented derive_seed(seed, 1000 + k), k = 0..R-1, for the built-in
// suite and for a user's models alike (mutation 394afe9d, 1000 - k in the user suite, survived
// without this: no built-in output reads the user suite). R = 8 at quick.
TEST(RegistryTest, EnsembleSeedsAreTheDocumentedOnes) {
  core::AgentModels m;
  for (int i = 0; i < 2; ++i)
    m.mdps.push_back(test::random_tiny_mdp(60 + static_cast<std::uint64_t>(i), {.S = 2, .A = 2, .H = 2}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(2, 2);
  const auto user = make_user_suite("quick", 7, m, Eigen::MatrixXd::Constant(2, 2, 0.5), "two tiny MDPs");
  const auto builtin = make_suite("quick", 7);
  for (const auto* ctx : {&user, &builtin}) {
    ASSERT_EQ(ctx->ensembles.size(), 1u);
    const auto& runs = ctx->ensembles[0].runs;
    ASSERT_EQ(runs.size(), 8u);
    for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(runs[k].options.seed, derive_seed(7, 1000 + k)) << k;
  }
}

TEST(RegistryTest, LabelsAreUniqueAndEveryStatementRunsOnTheQuickSuite) {
  const auto ctx = make_suite("quick", 3);
  std::set<std::string> seen;
  for (const auto& s : statements()) {
    EXPECT_TRUE(seen.insert(s.label).second) << "duplicate label " << s.label;
    EXPECT_EQ(find_statement(s.label), &s);
    const auto res = s.run(ctx);
    EXPECT_FALSE(res.empty()) << s.label << " evaluated nothing on the quick suite";
    for (const auto& r : res) EXPECT_EQ(r.label, s.label) << "a result of " << s.label << " carries another label";
  }
  EXPECT_EQ(find_statement("no such label"), nullptr);
  EXPECT_THROW(make_suite("huge", 0), InvalidInput);
}

}  // namespace
}  // namespace mdnpg::proofs_checks
