// The ascent group (Lemma `lemma ascent`, `tmp 4`, the steps of its proof, the H bounds and the
// facts of Section 4) on fixed instances: what each check shows, and a negative control per
// statement (a wrong L, a wrong mu_F, a wrong G, a corrupted V value, a direction that is not
// H y, a wrong divisor) that must make it fail.
#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <string>

#include "mdnpg/proofs_checks/ascent_checks.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"
#include "support/checks.hpp"

namespace mdnpg::proofs_checks {
namespace {

/// A run violating the lemma's condition (eta = 0.05, as in the suite).
const RunInstance& outside_run() {
  static const RunInstance r = [] {
    core::AgentModels m;
    for (int i = 0; i < 5; ++i)
      m.mdps.push_back(
          test::random_tiny_mdp(500 + static_cast<std::uint64_t>(i), {.S = 3, .A = 2, .H = 4, .gamma = 0.9}));
    m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
    core::MdnpgOptions o;
    o.iterations = 10;
    o.step_size = 0.05;
    o.seed = 11;
    o.preconditioner.damping = 0.1;
    return make_run_instance(m, test::ring_W(5), o, test::random_theta(4, 6), "tiny ring, eta 0.05");
  }();
  return r;
}

const std::vector<RunInstance>& inside_runs() { return ascent_condition_runs("quick", 3); }

using RunCheck = std::function<std::vector<CheckResult>(const RunInstance&, const PaperConstants&)>;
struct Named {
  std::string label;
  RunCheck f;
};
using enum ConditionRegion;
/// A step of the table (ascent_steps.cpp) in one region, labelled as the registry labels it.
Named step(AscentStep s, ConditionRegion region = Inside) {
  return {std::string(ascent_step_label(s)) + (region == Outside ? " (outside its condition)" : ""),
          [s, region](const RunInstance& r, const PaperConstants& c) { return check_ascent_step(s, r, c, region); }};
}
/// The lemma or tmp 4 in one region.
Named region_check(const char* label,
                   std::vector<CheckResult> (*f)(const RunInstance&, const PaperConstants&, ConditionRegion),
                   ConditionRegion region) {
  return {std::string(label) + (region == Outside ? " (outside its condition)" : ""),
          [f, region](const RunInstance& r, const PaperConstants& c) { return f(r, c, region); }};
}
// The statements that need no step-size condition, and those that do (from eq3 on).
const std::vector<Named> kUnconditional = {step(AscentStep::Eq1),
                                           {"tmp1", check_tmp1},
                                           {"tmp2", check_tmp2},
                                           step(AscentStep::Eq2),
                                           step(AscentStep::Eq4),
                                           step(AscentStep::Eq6),
                                           step(AscentStep::Eq6Fact),
                                           {"ascent: H lower bound", check_h_lower},
                                           {"ascent: H upper bound", check_h_upper},
                                           {"ascent: d = H y", check_d_equals_hy}};
const std::vector<Named> kConditional = {region_check("lemma ascent", check_lemma_ascent, Inside),
                                         region_check("tmp 4", check_tmp4, Inside), step(AscentStep::Eq3),
                                         step(AscentStep::Eq5), step(AscentStep::Tmp3)};
const std::vector<Named> kOutside = {region_check("lemma ascent", check_lemma_ascent, Outside),
                                     region_check("tmp 4", check_tmp4, Outside), step(AscentStep::Eq3, Outside),
                                     step(AscentStep::Eq5, Outside), step(AscentStep::Tmp3, Outside)};

std::vector<CheckResult> eq1(const RunInstance& r, const PaperConstants& c) {
  return check_ascent_step(AscentStep::Eq1, r, c);
}

using test::count_verdict;

TEST(AscentChecksTest, ConditionRunsHaveTheLargestStepTheLemmaAllows) {
  for (const auto& r : inside_runs()) {
    const auto c = paper_constants(r);
    EXPECT_EQ(r.options.step_size, c.mu_F / (8 * c.L)) << r.description;
    // How tiny: L = R H (M + H G)/(1 - gamma) = R 5 (0.5 + 10)/0.1 = 525 R for H = 5.
    EXPECT_NEAR(c.L, 525 * c.R, 1e-12 * 525 * c.R);
    EXPECT_LT(r.options.step_size, 3e-4);
    const auto s = check_ascent_step_size(r, c);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].verdict, Verdict::Holds);
    EXPECT_EQ(check_eq3_arithmetic(r, c)[0].verdict, Verdict::Tight);  // equality at eta = mu_F/(8L)
    std::cout << "[ascent] " << r.description << ": eta = mu_F/(8L) = " << r.options.step_size << "\n";
  }
}

TEST(AscentChecksTest, TheStepTableNamesEachStepAndItsCondition) {
  const auto& r = outside_run();
  const auto c = paper_constants(r);
  for (auto s : {AscentStep::Eq1, AscentStep::Eq2, AscentStep::Eq3, AscentStep::Eq4, AscentStep::Eq5,
                 AscentStep::Eq6Fact, AscentStep::Eq6, AscentStep::Tmp3}) {
    const bool conditional = s == AscentStep::Eq3 || s == AscentStep::Eq5 || s == AscentStep::Tmp3;
    EXPECT_EQ(ascent_step_needs_condition(s), conditional) << ascent_step_label(s);
    EXPECT_EQ(summarize(check_ascent_step(s, r, c)).label, ascent_step_label(s));
    // A step without a condition has no outside region.
    if (!conditional) {
      EXPECT_THROW(check_ascent_step(s, r, c, Outside), InvalidInput) << ascent_step_label(s);
    }
  }
}

TEST(AscentChecksTest, LemmaAndEveryStepHoldWhereTheLemmaApplies) {
  for (const auto& r : inside_runs()) {
    const auto c = paper_constants(r);
    for (const auto* group : {&kUnconditional, &kConditional})
      for (const auto& [label, f] : *group) {
        const auto res = f(r, c);
        const auto s = summarize(res);
        EXPECT_EQ(s.label, label);
        EXPECT_GT(s.evaluated, 0) << label;
        EXPECT_EQ(s.violations, 0) << label << ": " << s.worst.witness << " lhs " << s.worst.lhs << " rhs "
                                   << s.worst.rhs;
        EXPECT_EQ(count_verdict(res, Verdict::NotApplicable), 0) << label;  // the condition holds: everything evaluated
        std::cout << "[ascent] " << label << " worst ratio " << s.worst_ratio << " (" << r.description.substr(0, 60)
                  << ")\n";
      }
    // The lemma's sum form: one result per prefix T = 0..T_run.
    EXPECT_EQ(check_lemma_ascent(r, c).size(), r.states.size());
    for (const auto& [label, f] : kOutside) EXPECT_EQ(count_verdict(f(r, c), Verdict::NotApplicable), 1) << label;
  }
}

TEST(AscentChecksTest, FindingTheLemmaIsVacuousOnAlgorithmOneRuns) {
  // Finding (not an assumption): with the REINFORCE estimator (B = 1) the term
  // (76 G^2/mu_F^2) sum ||gradbar V - vbar||^2 dominates and the bound exceeds the left side by
  // more than 100x on every prefix T of the runs within the condition.
  for (const auto& r : inside_runs()) {
    if (r.options.gradient != core::GradientSource::Reinforce) continue;
    const auto s = summarize(check_lemma_ascent(r, paper_constants(r)));
    EXPECT_LT(s.worst_ratio, 1e-2) << s.worst.witness;
    std::cout << "[ascent] lemma worst: lhs " << s.worst.lhs << " rhs " << s.worst.rhs << " " << s.worst.witness
              << "\n";
  }
}

TEST(AscentChecksTest, FindingARowStochasticOnlyWDoesNotBreakTheStepsNumerically) {
  // The proof uses ybar^{t+1} = vbar^t (needs 1^T W = 1^T, Assumption `assumption 6`, which the
  // lemma does not list). With a W whose columns do not sum to 1 the identity is false, but the
  // slack of tmp1 .. the lemma is too large for it to show: finding, asserted.
  core::AgentModels m;
  for (int i = 0; i < 5; ++i)
    m.mdps.push_back(
        test::random_tiny_mdp(500 + static_cast<std::uint64_t>(i), {.S = 3, .A = 2, .H = 4, .gamma = 0.9}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  core::MdnpgOptions o;
  o.iterations = 10;
  o.seed = 11;
  o.preconditioner.damping = 0.1;
  Eigen::MatrixXd W = test::ring_W(5);
  W.row(0) << 0.8, 0.2, 0, 0, 0;
  RunInstance shell;
  shell.models = m;
  shell.W = W;
  shell.options = o;
  const auto c0 = paper_constants(shell);
  o.step_size = c0.mu_F / (8 * c0.L);
  const auto r = make_run_instance(m, W, o, test::random_theta(4, 6), "row-stochastic-only W");
  EXPECT_GT(summarize(check_average_tracking(r)).violations, 0);  // ybar^{t+1} != vbar^t
  const auto c = paper_constants(r);
  for (const auto& [label, f] :
       {Named{"tmp1", check_tmp1}, Named{"tmp2", check_tmp2}, step(AscentStep::Eq2), step(AscentStep::Eq3),
        step(AscentStep::Eq4), step(AscentStep::Eq5), step(AscentStep::Tmp3), region_check("tmp 4", check_tmp4, Inside),
        region_check("lemma ascent", check_lemma_ascent, Inside)})
    EXPECT_EQ(summarize(f(r, c)).violations, 0) << label;
}

TEST(AscentChecksTest, OutsideTheConditionTheLemmaIsNotApplicableButItsInequalityIsReported) {
  const auto& r = outside_run();
  const auto c = paper_constants(r);
  const auto cond = check_ascent_step_size(r, c);
  EXPECT_EQ(cond[0].verdict, Verdict::Fails);
  EXPECT_GT(cond[0].ratio, 1000.0);  // eta is thousands of times mu_F/(8L)
  EXPECT_NE(cond[0].witness.find("exceeds"), std::string::npos);
  EXPECT_EQ(check_eq3_arithmetic(r, c)[0].verdict,
            Verdict::Fails);  // the coefficient of ||d||^2 in step (c) is negative
  for (const auto& [label, f] : kConditional) {
    const auto res = f(r, c);
    EXPECT_EQ(count_verdict(res, Verdict::NotApplicable), static_cast<int>(res.size())) << label;
  }
  // Finding: the pathwise inequalities hold on this run anyway (informative, outside the proof).
  for (const auto& [label, f] : kOutside) {
    const auto s = summarize(f(r, c));
    EXPECT_EQ(s.label, label);
    EXPECT_EQ(s.evaluated, static_cast<int>(r.states.size()));
    EXPECT_EQ(s.violations, 0) << label << ": " << s.worst.witness;
    std::cout << "[ascent] " << label << " worst ratio " << s.worst_ratio << " (eta = 0.05)\n";
  }
  // The statements without condition are evaluated (and hold) here too.
  for (const auto& [label, f] : kUnconditional) EXPECT_EQ(summarize(f(r, c)).violations, 0) << label;
}

TEST(AscentChecksTest, UnderstatedLMakesTheSmoothnessStepsFail) {
  const auto& r = outside_run();
  auto c = paper_constants(r);
  c.L *= 1e-6;  // pretend V is much smoother than it is
  EXPECT_GT(summarize(check_ascent_step(AscentStep::Eq6Fact, r, c)).violations,
            0);  // ||grad V(thetabar) - gradbar V|| <= L ... fails
  EXPECT_GT(summarize(check_ascent_step(AscentStep::Eq6, r, c)).violations +
                summarize(check_ascent_step(AscentStep::Eq4, r, c)).violations + summarize(eq1(r, c)).violations,
            0);
  // With L this small the condition eta <= mu_F/(8L) "holds" for eta = 0.05: the lemma is now evaluated.
  EXPECT_EQ(check_ascent_step_size(r, c)[0].verdict, Verdict::Holds);
  const auto lemma = summarize(check_lemma_ascent(r, c));
  std::cout << "[ascent] lemma ascent with L understated 1e6x: " << lemma.violations << " violations, worst ratio "
            << lemma.worst_ratio << "\n";
}

TEST(AscentChecksTest, OverstatedMuFMakesTheUpperHBoundAndTmp1Fail) {
  for (const auto* r : {&outside_run(), &inside_runs()[0]}) {
    auto c = paper_constants(*r);
    c.mu_F *= 20;  // pretend F + eps I >= 20 eps I
    EXPECT_GT(summarize(check_h_upper(*r, c)).violations, 0);
    EXPECT_GT(summarize(check_tmp1(*r, c)).violations, 0);         // step (a): mu_F ||d_i||^2 <= <y_i, d_i> fails
    EXPECT_EQ(summarize(check_d_equals_hy(*r, c)).violations, 0);  // H itself is the run's: unaffected
  }
}

TEST(AscentChecksTest, UnderstatedGMakesTheLowerHBoundFail) {
  auto c = paper_constants(outside_run());
  c.G = 0.05;  // pretend H >= 20 I
  EXPECT_GT(summarize(check_h_lower(outside_run(), c)).violations, 0);
}

TEST(AscentChecksTest, ACorruptedValueMakesEq1Tmp4AndTheLemmaFail) {
  RunInstance r = inside_runs()[0];
  const auto c = paper_constants(r);
  const std::size_t k = 3;
  r.states[k].exact.value_at_mean_next -= 0.05;  // V(thetabar^4) understated by 0.05
  const auto e1 = eq1(r, c), t4 = check_tmp4(r, c), lemma = check_lemma_ascent(r, c),
             t3 = check_ascent_step(AscentStep::Tmp3, r, c);
  EXPECT_EQ(e1[k].verdict, Verdict::Fails) << e1[k].witness;
  EXPECT_EQ(t4[k].verdict, Verdict::Fails) << t4[k].witness;
  EXPECT_EQ(t3[k].verdict, Verdict::Fails) << t3[k].witness;
  EXPECT_EQ(lemma[k].verdict, Verdict::Fails) << lemma[k].witness;  // the prefix T = 3 uses V(thetabar^4)
  EXPECT_EQ(summarize(e1).violations, 1);                           // only that step
}

TEST(AscentChecksTest, ADirectionThatIsNotHyMakesTheIdentityFail) {
  RunInstance r = inside_runs()[0];
  const auto c = paper_constants(r);
  for (auto& st : r.states) st.d = st.y;  // the raw tracker (MDPGT's direction)
  const auto s = summarize(check_d_equals_hy(r, c));
  EXPECT_EQ(s.violations, s.evaluated);
  // What the other steps say about this corrupted instance (informative).
  for (const auto& [label, f] : kUnconditional) {
    const auto x = summarize(f(r, c));
    std::cout << "[ascent] d = y: " << label << " violations " << x.violations << "/" << x.evaluated << "\n";
  }
}

TEST(AscentChecksTest, SectionFourFacts) {
  const auto& r = outside_run();
  EXPECT_EQ(summarize(check_jensen_dbar(r)).violations, 0);
  EXPECT_GT(summarize(check_jensen_dbar(r, 25.0)).violations, 0);  // ||dbar||^2 <= ||d||^2/n^2 is false
  EXPECT_EQ(summarize(check_ones_kron_norm(r)).violations, 0);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(7, -1.0, 2.0);
  EXPECT_EQ(check_ones_kron_norm(x, 4, 4, "x").verdict, Verdict::Holds);
  EXPECT_EQ(check_ones_kron_norm(x, 4, 3, "x").verdict, Verdict::Fails);
  const auto cn = check_centering_norm(r);
  ASSERT_EQ(cn.size(), 1u);
  EXPECT_EQ(cn[0].verdict, Verdict::Holds);
  EXPECT_NEAR(cn[0].lhs, 1.0, 1e-13);
  // Forgetting the 1/n (I - J (x) I) gives the norm n - 1.
  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(15, 15);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) bad.block(3 * i, 3 * j, 3, 3).diagonal().array() -= 1.0;
  EXPECT_EQ(check_centering_norm(bad, 5, "I - J (x) I").verdict, Verdict::Fails);
  EXPECT_EQ(check_centering_norm(centering_operator(1, 3), 1, "n = 1").verdict, Verdict::NotApplicable);
  // n = 2 is the smallest n where the norm is 1 (mutation c1a5260b, < 2 to <= 2, survived without it).
  EXPECT_EQ(check_centering_norm(centering_operator(2, 3), 2, "n = 2").verdict, Verdict::Holds);
}

}  // namespace
}  // namespace mdnpg::proofs_checks
