// Evidence classes (check_result.hpp Evidence, proofs_checks/README.md): which evaluations count as
// support, and the statements whose comparisons are demoted at the suite's constants, each with the
// input that makes the same check independent again (its negative control).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/tabular/text.hpp"
#include "support/agents.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"

namespace mdnpg::proofs_checks {
namespace {

RunInstance evidence_run(const Eigen::MatrixXd& W, double damping = 0.1) {
  core::MdnpgOptions o;
  o.iterations = 6;
  o.step_size = 0.05;
  o.seed = 8;
  o.preconditioner.damping = damping;
  return make_run_instance(test::tiny_agent_models(static_cast<int>(W.rows())), W, o, test::random_theta(3, 6),
                           "tiny ring");
}

CheckResult holding(Evidence e) {
  auto r = check_le("x", "x", 1.0, 2.0, 0.0, "w");
  r.evidence = e;
  r.evidence_note = e == Evidence::Independent ? "" : to_string(e);
  return r;
}

TEST(EvidenceTest, SupportIsIndependentWhenAnyEvaluationIsAndFailuresCountWhateverTheClass) {
  auto s = summarize({holding(Evidence::Consistency), holding(Evidence::Structural)});
  EXPECT_EQ(s.support, Evidence::Structural);
  EXPECT_EQ(s.evaluations(Evidence::Consistency), 1);
  EXPECT_EQ(s.evidence_notes.size(), 2u);
  s = summarize({holding(Evidence::Consistency), holding(Evidence::Independent)});
  EXPECT_EQ(s.support, Evidence::Independent);
  s = summarize({holding(Evidence::Consistency)});
  EXPECT_EQ(s.support, Evidence::Consistency);
  auto bad = as_consistency(check_le("x", "x", 3.0, 2.0, 0.0, "w"), "one route");
  s = summarize({holding(Evidence::Independent), bad});
  EXPECT_EQ(s.verdict, Verdict::Fails);  // a one-route failure is still a failure
  EXPECT_EQ(check_condition("c", "c", 1, 2, "w").evidence, Evidence::Condition);
  // not applicable results are not evidence of any class
  s = summarize({not_applicable("x", "x", CheckKind::PathwiseInequality, "premise false")});
  EXPECT_EQ(s.evaluations(Evidence::Independent), 0);
}

TEST(EvidenceTest, KeyEqIsStructuralForRowStochasticWAndIndependentOtherwise) {
  const auto ok = summarize(check_key_eq(evidence_run(test::ring_W(5))));
  EXPECT_EQ(ok.support, Evidence::Structural);
  ASSERT_EQ(ok.evidence_notes.size(), 1u);
  EXPECT_NE(ok.evidence_notes[0].find("W 1 != 1"), std::string::npos);
  // the input where it can fail: W 1 = 1.05, then the same check is evidence, and fails
  const auto bad = summarize(check_key_eq(evidence_run(test::ring_W(5) * 1.05)));
  EXPECT_EQ(bad.support, Evidence::Independent);
  EXPECT_GT(bad.violations, 0);
}

TEST(EvidenceTest, EqDIsStructuralAtTheSuitesConstantsAndIsAlsoEvaluatedWhereItCanFail) {
  const auto r = evidence_run(test::ring_W(5));
  const auto c = paper_constants(r);
  ASSERT_GE(c.G * c.G / (2 * c.mu_F * c.mu_F), 1.0);
  const auto res = check_eq_d(r, c);
  const auto s = summarize(res);
  EXPECT_EQ(s.evaluations(Evidence::Structural), static_cast<int>(r.states.size()));
  EXPECT_EQ(s.evaluations(Evidence::Independent),
            static_cast<int>(r.states.size()));  // at eps' in (G/sqrt2, G - lambda_max]
  EXPECT_EQ(s.support, Evidence::Independent);
  EXPECT_EQ(s.violations, 0) << s.worst.witness;
  // the note names the coefficient that makes it structural (mutation 51b3cd59)
  ASSERT_EQ(s.evidence_notes.size(), 1u);
  EXPECT_NE(s.evidence_notes[0].find("= " + format_value(c.G * c.G / (2 * c.mu_F * c.mu_F)) + " >= 1"),
            std::string::npos)
      << s.evidence_notes[0];
  double lambda_max = 0;
  for (const auto& st : r.states)
    for (Eigen::Index i = 0; i < st.exact.agent.rows(); ++i) lambda_max = std::max(lambda_max, st.exact.agent(i, 1));
  for (const auto& x : res)
    if (x.evidence == Evidence::Independent) {
      const auto at = x.witness.find("re-preconditioned at eps' = ");
      ASSERT_NE(at, std::string::npos);
      EXPECT_GT(x.ratio, 0.0);  // the inequality has content there: lhs > 0
      // eps' keeps the premise eig of H: lambda_max(F) + eps' <= G, and G^2/(2 eps'^2) < 1 (mutation 120f936a)
      const double eps = std::stod(x.witness.substr(at + 28));
      EXPECT_LE(lambda_max + eps, c.G);
      EXPECT_GT(eps, c.G / std::sqrt(2.0));
    }
  // mu_F overstated 100x: the coefficient drops below 1, so nothing is structural, and it fails
  auto bad = c;
  bad.mu_F *= 100;
  const auto b = summarize(check_eq_d(r, bad));
  EXPECT_EQ(b.evaluations(Evidence::Structural), 0);
  EXPECT_GT(b.violations, 0);
}

TEST(EvidenceTest, EigOfHIsStructuralForTabularSoftmaxUntilGFallsBelowOneHalfPlusEps) {
  const auto r = evidence_run(test::ring_W(5));
  auto c = paper_constants(r);
  EXPECT_EQ(summarize(check_eig_of_h(r, c)).support, Evidence::Structural);
  EXPECT_EQ(summarize(check_fisher_norm_le_G(r, c)).support, Evidence::Structural);
  c.G = 0.5 + c.mu_F;  // at the threshold 1/2 + eps it still cannot fail (mutation f3c449fb)
  EXPECT_EQ(summarize(check_eig_of_h(r, c)).support, Evidence::Structural);
  c.G = 0.5 + c.mu_F - 1e-3;  // below the structural threshold 1/2 + eps: evidence again
  EXPECT_EQ(summarize(check_eig_of_h(r, c)).support, Evidence::Independent);
}

TEST(EvidenceTest, AssumptionFourDampedPartIsStructuralOnlyWhileMuFIsAtMostEps) {
  const auto r = evidence_run(test::ring_W(5));
  const double eps = 0.1;
  auto damped = [&](double mu) {
    std::vector<CheckResult> out;
    for (const auto& x : check_assumption_4(r, mu, eps))
      if (x.equation.find("(damped)") != std::string::npos) out.push_back(x);
    return summarize(out);
  };
  EXPECT_EQ(damped(eps).support, Evidence::Structural);
  const auto over = damped(2 * eps);  // claims more than F + eps I gives: evidence, and fails
  EXPECT_EQ(over.support, Evidence::Independent);
  EXPECT_GT(over.violations, 0);
}

TEST(EvidenceTest, LinearSpeedupAlgebraIsStructuralAndNotApplicableBelowNSquared) {
  const auto* s = find_statement("remark: linear speedup");
  ASSERT_NE(s, nullptr);
  const auto res = s->run(SuiteContext{});
  int structural = 0, below = 0, would_fail = 0;
  for (const auto& x : res) {
    if (x.evidence == Evidence::Structural && x.verdict != Verdict::NotApplicable) ++structural;
    if (x.verdict == Verdict::NotApplicable) {
      ++below;
      if (x.witness.find("fails") != std::string::npos) ++would_fail;
    }
  }
  EXPECT_GT(structural, 0);
  EXPECT_GT(below, 0);
  EXPECT_GT(would_fail, 0);  // below n^2 the inequalities do fail: the premise is what makes them hold
  EXPECT_EQ(summarize(res).violations, 0);
}

}  // namespace
}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {
namespace {

// The box bound of the localised Theorem: sup Var(omega) over ||theta||_inf <= R is at most
// r_R^H - 1. Checked against the exact DP Var(omega) (importance_weight_moment, an independent
// route) at random pairs in the box and at the corners that maximise one action's ratio; a box
// understated (R = 0.5 for pairs at radius 2) is exceeded (negative control).
TEST(EvidenceTest, LocalisedOmegaVarianceBoundHoldsInItsBoxAndFailsOutside) {
  const auto models = test::tiny_agent_models(1);
  const auto& mdp = models.mdps[0];
  const auto& par = *models.parametrization;
  const int A = par.num_actions(), H = mdp.horizon();
  const double R = 2.0;
  const double bound = box_omega_variance_bound(A, R, H);
  Rng rng(5);
  auto in_box = [&] {
    std::vector<double> th(static_cast<std::size_t>(par.num_params()));
    for (auto& x : th) x = rng.uniform(-R, R);
    return th;
  };
  for (int k = 0; k < 20; ++k) EXPECT_LE(omega_variance(mdp, par, in_box(), in_box()), bound) << k;
  std::vector<double> up(static_cast<std::size_t>(par.num_params()), -R), down(up.size(), R);
  for (int x = 0; x < par.num_states(); ++x) {
    up[static_cast<std::size_t>(x * A)] = R;
    down[static_cast<std::size_t>(x * A)] = -R;
  }
  const double corner = omega_variance(mdp, par, down, up);  // sampling avoids action 0, theta~ prefers it
  EXPECT_LE(corner, bound);
  EXPECT_GT(corner, box_omega_variance_bound(A, 0.5, H));  // the understated box is exceeded
  // r_R = 1 at R = 0: one policy, omega = 1
  EXPECT_EQ(box_omega_variance_bound(A, 0.0, H), 0.0);
}

// The localisation radius is the largest |theta| over every iterate theta^0..theta^T and theta^{T+1}
// (mutation 719f3617 took the min with theta^{T+1}).
TEST(EvidenceTest, LocalisationRadiusCoversEveryIterate) {
  auto r = evidence_run(test::ring_W(5));
  double R = r.theta_final.cwiseAbs().maxCoeff();
  for (const auto& st : r.states) R = std::max(R, st.theta.cwiseAbs().maxCoeff());
  EXPECT_EQ(localisation_radius(r), R);
  r.theta_final(0, 0) = 10 * R;  // a final iterate beyond all the others sets the box
  EXPECT_EQ(localisation_radius(r), 10 * R);
}

// The localised Theorem needs only two runs for its interval (mutation 3b491601 asked for three).
TEST(EvidenceTest, LocalisedTheoremBoundOnTheSmallestEnsemble) {
  Ensemble e;
  e.description = "two tiny runs";
  for (std::uint64_t seed : {1u, 2u}) {
    auto r = evidence_run(test::ring_W(5));
    r.options.seed = seed;
    e.runs.push_back(std::move(r));
  }
  const auto res = check_theorem_localised_bound(e);
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].samples, 2);
  EXPECT_NE(res[0].verdict, Verdict::Fails) << res[0].witness;
}

}  // namespace
}  // namespace mdnpg::proofs_checks
