// Theorem `main result`, Corollary `corollary` and the Remarks: hand-derived values, the findings
// asserted as findings, and a negative control for every check.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/proofs_checks/theorem_checks.hpp"
#include "mdnpg/tabular/text.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"

namespace mdnpg::proofs_checks {
namespace {

RunInstance tiny_run(double eta, double beta, std::uint64_t seed, int T = 6) {
  core::AgentModels m;
  for (int i = 0; i < 3; ++i)
    m.mdps.push_back(
        test::random_tiny_mdp(500 + static_cast<std::uint64_t>(i), {.S = 3, .A = 2, .H = 4, .gamma = 0.9}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  core::MdnpgOptions o;
  o.iterations = T;
  o.step_size = eta;
  o.momentum = beta;
  o.seed = seed;
  o.preconditioner.damping = 0.1;
  return make_run_instance(m, test::ring_W(3) * 0.5 + Eigen::MatrixXd::Identity(3, 3) * 0.5, o,
                           std::vector<double>(6, 0.0), "3 tiny MDPs, lazy ring");
}

TheoremConstants simple_constants() {
  // rho = 0.5, mu_F = 0.1, G = 2 (kappa_F = 20), L = 3, Phi^2 = 16, nubar^2 = 1, Delta = 1, n = 4.
  TheoremConstants k;
  k.rho = 0.5;
  k.mu_F = 0.1;
  k.G = 2;
  k.kappa_F = 20;
  k.L = 3;
  k.Phi2 = 16;
  k.nubar2 = 1;
  k.delta = 1;
  k.grad0_norm2 = 2;
  k.n = 4;
  const double g = 0.75;
  k.eta_max = 0.1 * g * g * g / (20 * std::sqrt(1632000.0 * 25));
  k.corollary_T_min = std::pow(1632000.0, 1.5) * 16 / std::pow(g, 9);
  k.eta_max_ascent = 0.1 / 24;
  k.eta_max_tracking = 0.1 * g / (24 * std::sqrt(2.0) * 4);
  return k;
}

TEST(TheoremChecksTest, BoundTermsMatchTheTheoremByHand) {
  const auto k = simple_constants();
  // eta = 0.01, beta = 0.1, B = 2, T = 10, k2 = 400, 1-rho^2 = 0.75:
  const auto t = k.bound_terms(0.01, 0.1, 2, 10);
  const double expect[8] = {8 * 4 * 1 / (10 * 0.01 * 0.1), 76 * 400 / (4 * 10 * 0.1 * 2),
                            152 * 0.1 * 400 / 4,           44 * 0.25 * 400 / (10 * 2 * 0.75),
                            352 * 0.01 * 400 / 0.5625,     352 * 0.1 * 400 / (10 * 2 * 0.5625),
                            704 * 400 * 1e-3 / 0.5625,     44 * 0.25 * 400 * 2 / (4 * 10 * 0.75)};
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(t[j], expect[j], 1e-12 * expect[j]) << "term " << j;  // a few roundings each
  // beta interval: beta_min(eta_max) = 1/n exactly (the interval closes at eta_max).
  EXPECT_NEAR(k.beta_min(k.eta_max), 1.0 / k.n, 1e-12);
}

TEST(TheoremChecksTest, ConditionsGlobalFormAdmitNoStepSize) {
  const auto r = tiny_run(0.05, 0.2, 1);
  const auto c = paper_constants(r);
  const auto global = theorem_constants(c, r, delta_upper_bound(r), true);
  EXPECT_TRUE(std::isinf(global.Phi2));  // W_omega = +inf
  const auto g = check_theorem_invoked_conditions(global, "tiny");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].verdict, Verdict::Fails);  // finding: no eta > 0 satisfies the Theorem with the paper's constants
  const auto local = theorem_constants(c, r, delta_upper_bound(r), false);
  EXPECT_GT(local.eta_max, 0.0);
  for (const auto& x : check_theorem_invoked_conditions(local, "tiny"))
    EXPECT_EQ(x.verdict, Verdict::Holds) << x.equation;
  // Negative control: a kappa_F far below 1 (impossible: G >= mu_F) makes the Theorem's bound
  // exceed the ascent lemma's: eta_max/eta_ascent = 8 L (1-rho^2)^3/(kappa sqrt(1632000 (L^2+Phi^2))).
  auto bad = local;
  bad.eta_max = bad.eta_max * bad.kappa_F / 1e-6;
  bool failed = false;
  for (const auto& x : check_theorem_invoked_conditions(bad, "bad")) failed |= x.verdict == Verdict::Fails;
  EXPECT_TRUE(failed);
}

TEST(TheoremChecksTest, CorollaryChoicesViolateTheTheoremsBetaCondition) {
  const auto k = simple_constants();
  const auto res = check_corollary_conditions(k, "simple");
  ASSERT_EQ(res.size(), 16u);
  const double g = 0.75, factors[] = {1 + 1e-9, 10.0, 1e3, 1e6};
  for (std::size_t j = 0; j < res.size(); j += 4) {
    EXPECT_EQ(res[j].verdict, Verdict::Holds) << res[j].witness;  // eta < eta_max above the threshold
    EXPECT_EQ(res[j + 1].verdict, Verdict::Fails)
        << res[j].witness;  // finding: beta_min(eta)/beta = 1632000/(1-rho^2)^6
    EXPECT_NEAR(res[j + 1].ratio, 1632000.0 / std::pow(g, 6), 1e-9 * 1632000.0 / std::pow(g, 6));
    EXPECT_EQ(res[j + 2].verdict, Verdict::Holds);  // beta < 1/n once T > n^2
    // The proof's eta (sqrt(L^2 + Phi), Phi = 4): eta_proof/eta_max = sqrt(25/13) f^{-1/3}, above 1
    // just over the threshold (f = 1 + 1e-9), below it from f = 10 on.
    const double f = factors[j / 4], want = std::sqrt(25.0 / 13.0) / std::cbrt(f);
    EXPECT_NEAR(res[j + 3].ratio, want, 1e-12 * want) << res[j + 3].witness;
    EXPECT_EQ(res[j + 3].verdict == Verdict::Fails, j == 0) << res[j + 3].witness;
  }
  // Negative control of the eta condition: below the threshold eta(T) exceeds eta_max.
  const auto ch = corollary_choice(k, 0.5 * k.corollary_T_min);
  EXPECT_GT(ch.eta, k.eta_max);
  EXPECT_EQ(ch.B, std::ceil(std::cbrt(0.5 * k.corollary_T_min) / std::pow(4.0, 2.0 / 3)));
}

// The proof of the Corollary step by step: every step holds at the proof's choices and is
// Structural; each fails when the premise it uses is broken (B without its ceiling, another beta,
// the statement's eta, rho > 1).
TEST(TheoremChecksTest, CorollaryProofStepsFollowAndFailWithoutTheirPremises) {
  const auto k = simple_constants();
  const auto res = check_corollary_proof_steps(k, "simple");
  ASSERT_EQ(res.size(), 4 * corollary_step_labels().size());  // four T from the threshold up
  for (const auto& r : res) {
    EXPECT_NE(r.verdict, Verdict::Fails) << r.label << ": " << r.witness;
    EXPECT_EQ(r.evidence, Evidence::Structural) << r.label;
    EXPECT_FALSE(r.evidence_note.empty()) << r.label;
  }
  const double T = 10 * k.corollary_T_min;
  const auto ch = corollary_proof_choice(k, T);
  auto fails = [&](const TheoremConstants& kk, const CorollaryChoice& c, const std::string& label) {
    for (const auto& r : check_corollary_proof_steps_at(kk, "control", T, c))
      if (r.label == label) return r.verdict == Verdict::Fails;
    ADD_FAILURE() << label;
    return false;
  };
  auto half_B = ch;
  half_B.B = 0.5 * ch.B;  // below T^{1/3}/n^{2/3}: 1/B too large
  for (const char* l : {"corollary: step 2", "corollary: step 4", "corollary: step 6"})
    EXPECT_TRUE(fails(k, half_B, l)) << l;
  auto other_beta = ch;
  other_beta.beta = 1.01 * ch.beta;
  for (const char* l : {"corollary: step 3", "corollary: step 5", "corollary: step 7"})
    EXPECT_TRUE(fails(k, other_beta, l)) << l;
  // The statement's eta (sqrt(L^2 + Phi^2), Phi = 4): step 1's identity and the chain fail (the
  // chain is then `corollary`'s own finding).
  const auto stated = corollary_choice(k, T);
  EXPECT_TRUE(fails(k, stated, "corollary: step 1"));
  EXPECT_TRUE(fails(k, stated, "corollary: chain"));
  EXPECT_FALSE(fails(k, ch, "corollary: chain"));
  auto big_rho = k;
  big_rho.rho = 1.05;  // 44 rho^2 + 352 > 396
  EXPECT_TRUE(fails(big_rho, ch, "corollary: step collect"));
  big_rho.rho = 1.0;  // 1/(1-rho^2) undefined: not applicable
  for (const auto& r : check_corollary_proof_steps(big_rho, "rho = 1")) EXPECT_EQ(r.verdict, Verdict::NotApplicable);
}

TEST(TheoremChecksTest, CorollaryBoundAsPrintedFailsWhenPhiExceedsOne) {
  auto k = simple_constants();  // Phi = 4 > 1: sqrt(L^2 + Phi) < sqrt(L^2 + Phi^2)
  bool printed_fails = false;
  for (const auto& x : check_corollary_bound(k, "simple", true)) printed_fails |= x.verdict == Verdict::Fails;
  EXPECT_TRUE(printed_fails);
  for (const auto& x : check_corollary_bound(k, "simple", false)) EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
  // With Phi <= 1 the printed first term is the larger one and the printed bound holds.
  k.Phi2 = 0.25;
  for (const auto& x : check_corollary_bound(k, "simple", true)) EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
  // Negative control of the consistent bound: an understated nubar^2 on the Corollary side only
  // is not expressible, so understate Delta in the Corollary by evaluating it with Delta/2.
  auto half = simple_constants();
  const double T = 10 * half.corollary_T_min;
  const auto ch = corollary_choice(half, T);
  const double theorem = half.bound(ch.eta, ch.beta, ch.B, T);
  half.delta /= 2;
  EXPECT_GT(theorem, corollary_bound_consistent(half, T));
}

TEST(TheoremChecksTest, SteadyStateRemark) {
  // Complete graph: 152 beta nu k2/n decreases and the rho terms are constant: holds.
  for (const auto& x : check_steady_state_decreases_in_n("complete", rho_complete, 16, 1.0, 20.0))
    EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
  // Ring: 1 - rho^2 ~ (4 pi^2/3)/n^2 makes the beta^2 term grow like n^4: finding.
  bool ring_fails = false;
  for (const auto& x : check_steady_state_decreases_in_n("ring", rho_ring, 16, 1.0, 20.0))
    ring_fails |= x.verdict == Verdict::Fails;
  EXPECT_TRUE(ring_fails);
  // The rho-term relative to the 1/n term, by hand at n_max = 16 on the ring, beta = 0.1 -> 0.01:
  // (352 b^2/g^2 + 704 b^3/g^2)/(152 b/n) with g = 1 - rho^2 (mutation 06311692 used 1 + rho^2).
  const double g = 1 - rho_ring(16) * rho_ring(16);
  auto rel = [&](double b) { return (352 * b * b / (g * g) + 704 * b * b * b / (g * g)) / (152 * b / 16); };
  int seen = 0;
  for (const auto& x : check_steady_state_decreases_in_n("ring", rho_ring, 16, 1.0, 20.0))
    if (x.equation.rfind("rho-term", 0) == 0 &&
        x.witness.find("beta = " + format_value(0.1) + " ->") != std::string::npos) {
      ++seen;
      EXPECT_NEAR(x.rhs, rel(0.1), 1e-12 * rel(0.1));
      EXPECT_NEAR(x.lhs, rel(0.01), 1e-12 * rel(0.01));
    }
  EXPECT_EQ(seen, 1);
  EXPECT_NEAR(rho_ring(5), 1.0 / 3 + 2.0 / 3 * std::cos(2 * M_PI / 5), 1e-15);
  EXPECT_NEAR(rho_ring(4), 1.0 / 3, 1e-15);
}

TEST(TheoremChecksTest, LinearSpeedupAlgebra) {
  for (const auto& x : check_linear_speedup_algebra({1, 3, 10}, {100.0, 1e4, 1e8}))
    EXPECT_NE(x.verdict, Verdict::Fails) << x.equation << " " << x.witness;
  // Negative control: T < n^2 breaks n^{2/3} T^{-4/3} <= (nT)^{-2/3}.
  const auto bad = check_linear_speedup_algebra({10}, {50.0});
  EXPECT_EQ(bad[0].verdict, Verdict::Fails);
}

TEST(TheoremChecksTest, TheoremBoundOnAnEnsemble) {
  // Inside the conditions: eta = eta_max/2 from a pilot, beta = 1/(2n).
  const auto pilot = tiny_run(0.05, 0.2, 1);
  const auto k = theorem_constants(paper_constants(pilot), pilot, delta_upper_bound(pilot), false);
  Ensemble e;
  e.description = "tiny";
  for (std::uint64_t s = 0; s < 4; ++s) e.runs.push_back(tiny_run(0.5 * k.eta_max, 0.5 / 3, s));
  const auto in = check_theorem_bound(e, "main result", true);
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(in[0].kind, CheckKind::MonteCarloInequality);
  EXPECT_EQ(in[0].verdict, Verdict::Vacuous) << in[0].witness;  // the bound is astronomically loose (ratio ~1e-12)
  // beta exactly at beta_min(eta), the condition's closed end (read back from the witness, printed
  // to round-trip): inside; one ulp below: outside (mutation 8e35fc09, <= to <, survived without it).
  // beta_min depends on eta and the path's constants, not on beta, so only the option is changed.
  const auto at = in[0].witness.find("(interval [");
  ASSERT_NE(at, std::string::npos) << in[0].witness;
  const double bmin = std::stod(in[0].witness.substr(at + 11));
  for (double beta : {bmin, std::nextafter(bmin, 0.0)}) {
    auto edge = e;
    for (auto& r : edge.runs) r.options.momentum = beta;
    EXPECT_EQ(check_theorem_bound(edge, "main result", true)[0].verdict == Verdict::NotApplicable, beta < bmin)
        << beta << " against beta_min " << bmin;
  }
  // Outside the conditions, required: not applicable.
  Ensemble out;
  out.description = "outside";
  for (std::uint64_t s = 0; s < 3; ++s) out.runs.push_back(tiny_run(0.05, 0.2, s));
  EXPECT_EQ(check_theorem_bound(out, "main result", true)[0].verdict, Verdict::NotApplicable);
  // Negative control: gradients inflated beyond the bound must fail.
  for (auto& r : e.runs)
    for (auto& rec : r.records) rec.grad_norm2_avg = 1e30;
  EXPECT_EQ(check_theorem_bound(e, "main result", true)[0].verdict, Verdict::Fails);
}

// The Theorem's proof from the lemmas to the 8-term bound, step by step: every coefficient step
// follows inside the conditions, and the last-but-one line expands to the eight terms. Negative
// controls: Phi^2 understated when eta_max and beta_min were computed (so (eta, beta) are outside
// the true conditions) breaks steps (i) and (iii); no admissible eta leaves every step not applicable.
TEST(TheoremProofSteps, EveryCoefficientStepFollowsInsideTheConditions) {
  PaperConstants c;
  c.rho = 0.5;
  c.mu_F = 0.1;
  c.G = 2;
  c.M = 0.5;
  c.L = 300;
  c.L_g = 20;
  c.C_g = 50;
  c.W_omega_path = 0.01;
  c.H = 4;
  c.n = 5;
  c.nubar2_Cg = 2500;
  c.kappa_F = c.G / c.mu_F;
  auto k = theorem_constants_given_W_omega(c, 0.01);
  k.delta = 1;
  k.grad0_norm2 = 0.3;
  const auto res = check_theorem_proof_steps(k, "hand constants", 2, 100);
  ASSERT_EQ(res.size(), 8u * 9u);  // 8 steps at 3 x 3 (eta, beta)
  for (const auto& r : res) EXPECT_NE(r.verdict, Verdict::Fails) << r.label << ": " << r.witness;
  // beta 1e7 below beta_min(eta) (step (i) has a slack of ~1e6 inside): outside the conditions,
  // steps (i) and (ii) do not follow
  const double eta = 0.5 * k.eta_max;
  int broken = 0;
  for (const auto& r : check_theorem_proof_steps_at(k, "beta below beta_min", 2, 100, {{eta, 1e-7 * k.beta_min(eta)}}))
    if (r.verdict == Verdict::Fails) {
      ++broken;
      EXPECT_TRUE(r.label == "main result: step (i)" || r.label == "main result: step (ii)") << r.label;
    }
  EXPECT_EQ(broken, 2);
  auto none = k;
  none.eta_max = 0;
  for (const auto& r : check_theorem_proof_steps(none, "no eta", 2, 100)) EXPECT_EQ(r.verdict, Verdict::NotApplicable);
}

}  // namespace
}  // namespace mdnpg::proofs_checks
