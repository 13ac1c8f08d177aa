// The path group on fixed instances: what each check shows on real runs, and a negative control
// for each (an understated rho or Phi, a corrupted tracker, a swapped importance ratio, a sequence
// violating Lemma 6's premise) that must make the check fail.
#include <gtest/gtest.h>

#include <cmath>

#include "mdnpg/core/conditional_moments.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/path_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/random.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"
#include "support/checks.hpp"

namespace mdnpg::proofs_checks {
namespace {

core::AgentModels path_models(int n, int S = 3, int A = 2, int H = 4) {
  core::AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(
        test::random_tiny_mdp(500 + static_cast<std::uint64_t>(i), {.S = S, .A = A, .H = H, .gamma = 0.9}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  return m;
}

core::MdnpgOptions opts(double eta, double beta, int T, std::uint64_t seed, int B = 1) {
  core::MdnpgOptions o;
  o.iterations = T;
  o.step_size = eta;
  o.momentum = beta;
  o.batch_size = B;
  o.seed = seed;
  o.preconditioner.damping = 0.1;
  return o;
}

const RunInstance& ring_run() {
  static const RunInstance r = make_run_instance(path_models(5), test::ring_W(5), opts(0.05, 0.2, 12, 8),
                                                 test::random_theta(3, 6), "tiny ring, eta=0.05, beta=0.2");
  return r;
}
const RunInstance& ring_run_beta0() {
  static const RunInstance r = make_run_instance(path_models(5), test::ring_W(5), opts(0.05, 0.0, 8, 9),
                                                 test::random_theta(4, 6), "tiny ring, eta=0.05, beta=0");
  return r;
}

int violations(const std::vector<CheckResult>& res) { return summarize(res).violations; }
using test::count_verdict;

// The tracker recomputed with y^{t+1} = W (y^t + v^t) (v^{t-1} never subtracted): the
// "corrupted tracker" negative control.
RunInstance corrupted_tracker(const RunInstance& r) {
  RunInstance bad = r;
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(r.states[0].y.rows(), r.states[0].y.cols());
  for (auto& st : bad.states) {
    y = (y + st.v) * r.W.transpose();  // columns are agents: (W (x) I) y is y W^T
    st.y = y;
  }
  return bad;
}

// ------------------------------------------------------------------ eq Y2
TEST(PathChecksTest, Y2HoldsPathwiseOnARingRun) {
  const auto& r = ring_run();
  const auto res = check_y2(r, paper_constants(r));
  const auto s = summarize(res);
  EXPECT_EQ(s.evaluated, 13);
  EXPECT_EQ(s.violations, 0) << s.worst.witness;
  EXPECT_GT(s.worst_ratio, 0.01);  // not vacuous: the tracker's Young split is reasonably tight
}

TEST(PathChecksTest, Y2FailsWithAnUnderstatedRhoOrACorruptedTracker) {
  const auto& r = ring_run();
  auto c = paper_constants(r);
  auto bad = c;
  bad.rho = 0.3 * c.rho;
  EXPECT_GT(violations(check_y2(r, bad)), 0);
  EXPECT_GT(violations(check_y2(corrupted_tracker(r), c)), 0);
  // The tracker identity itself: the run's tracker is W (y + v^t - v^{t-1}) exactly.
  const auto& s1 = r.states[1];
  const Eigen::MatrixXd y2 = (r.states[0].y + s1.v - r.states[0].v) * r.W.transpose();
  EXPECT_LT((y2 - s1.y).norm(), 64 * 5 * 1.2e-16 * (y2.norm() + 1));
}

// ------------------------------------------------------------------ diff theta
TEST(PathChecksTest, DiffThetaHoldsAndFailsWithAnOverstatedMuF) {
  const auto& r = ring_run();
  const auto c = paper_constants(r);
  const auto s = summarize(check_diff_theta(r, c));
  EXPECT_EQ(s.evaluated, 13);
  EXPECT_EQ(s.violations, 0) << s.worst.witness;
  auto bad = c;
  bad.mu_F = 100 * c.mu_F;  // pretend H^t is 100x smaller: the step bound at t = 1 (theta^0 consensual) breaks
  EXPECT_GT(violations(check_diff_theta(r, bad)), 0);
}

// ------------------------------------------------------------------ eq Y1
TEST(PathChecksTest, Y1ExactValueMatchesMonteCarloOverTheInitialBatch) {
  // E||y^1 - 1 ybar^1||^2 by B12 vs the mean over R independent initial batches (runs with T = 0).
  const auto W = test::ring_W(5);
  const auto theta0 = test::random_theta(11, 6);
  const int R = 400, B = 2;
  const auto probe = make_run_instance(path_models(5), W, opts(0.05, 0.2, 0, 1, B), theta0, "probe");
  const auto exact = exact_initial_tracking_error(probe);
  const double naive =
      core::consensus_error(probe.states[0].exact.grad_local * W.transpose());  // ||((W-J/n)(x)I) m||^2 alone
  double sum = 0, sum2 = 0;
  for (int k = 0; k < R; ++k) {
    const auto r = make_run_instance(
        path_models(5), W, opts(0.05, 0.2, 0, derive_seed(77, static_cast<std::uint64_t>(k)), B), theta0, "mc");
    EXPECT_NEAR(exact_initial_tracking_error(r), exact, 1e-12 * exact);  // the exact value does not depend on the batch
    const double x = core::consensus_error(r.states[0].y);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / R, sd = std::sqrt((sum2 - R * mean * mean) / (R - 1));
  // 4.4 standard errors: a false alarm has probability < 1e-5 (normal approximation, R = 400).
  EXPECT_NEAR(mean, exact, 4.4 * sd / std::sqrt(R))
      << "exact " << exact << " MC " << mean << " +- " << sd / std::sqrt(R);
  // And the Monte Carlo resolves the variance part: the mean is far from the naive ||((W-J/n)(x)I) m||^2.
  EXPECT_GT(std::abs(mean - naive), 4.4 * sd / std::sqrt(R)) << "naive " << naive;
}

TEST(PathChecksTest, Y1HoldsForEveryNubarChoiceAndFailsWithAnUnderstatedRho) {
  const auto& r = ring_run();
  const auto c = paper_constants(r);
  const auto res = check_y1(r, c);
  ASSERT_EQ(res.size(), 3u);
  for (const auto& x : res) {
    EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
    EXPECT_EQ(x.kind, CheckKind::ConditionalInequality);
  }
  // The three right sides are ordered as the nubar^2 choices (mean at theta^0 <= path max <= C_g^2).
  EXPECT_LE(res[0].rhs, res[1].rhs);
  EXPECT_LE(res[1].rhs, res[2].rhs);
  auto bad = c;
  bad.rho = 0.5 * c.rho;
  EXPECT_GT(violations(check_y1(r, bad)), 0);
  // The complete graph W = J/n: rho = 0 and both sides vanish (here W - J/n is exactly 0); what
  // separates them is the derived floor 16 (2 n u)^2 (||m||^2 + sum Var/B), the rounding bound of
  // W - J/n, not an absolute 1e-14 (which would let an lhs of 1e-14 pass at rho = 0).
  const auto full = make_run_instance(path_models(5), Eigen::MatrixXd::Constant(5, 5, 0.2), opts(0.05, 0.2, 2, 8),
                                      test::random_theta(3, 6), "complete graph");
  const auto cr = check_y1(full, paper_constants(full));
  for (const auto& x : cr) {
    EXPECT_NE(x.verdict, Verdict::Fails) << x.witness << " lhs " << x.lhs << " rhs " << x.rhs << " tol " << x.tolerance;
    EXPECT_LE(std::abs(x.lhs), x.tolerance) << x.lhs;
    EXPECT_LT(x.tolerance, 1e-25);  // a rounding floor, not the 1e-14 of before
  }
}

// ------------------------------------------------------------------ fact 1
TEST(PathChecksTest, Fact1HoldsConditionallyAndItsCoefficientClaimHolds) {
  const auto& r = ring_run();
  const auto c = paper_constants(r);
  const auto s = summarize(check_fact1(r, c));
  EXPECT_EQ(s.violations, 0) << s.worst.witness;
  EXPECT_GT(s.evaluated, 0);
  for (const auto& x : check_fact1_coefficient(c, 0.2)) EXPECT_EQ(x.verdict, Verdict::Holds) << x.witness;
  // The coefficient claim as an identity of the algebra: coef(0) = 8 Phi^2 - ... <= 12 Phi^2; with
  // L_g^2 > 12 Phi^2 / 4 (impossible for real constants) it would fail: a negative control.
  auto bad = c;
  bad.Phi2 = 0.1 * c.Phi2;
  EXPECT_EQ(check_fact1_coefficient(bad, 0.2)[0].verdict, Verdict::Fails);
}

TEST(PathChecksTest, Fact1FailsWithAnUnderstatedPhi) {
  // beta = 0: the right side is coef ||theta^{t+1} - theta^t||^2 alone; with L_g = C_omega = 0
  // (Phi understated to 0) it is 0 while E||v^{t+1} - v^t||^2 > 0.
  const auto& r = ring_run_beta0();
  auto c = paper_constants(r);
  EXPECT_EQ(violations(check_fact1(r, c)), 0);
  c.L_g = 0;
  c.C_omega2 = 0;
  EXPECT_GT(violations(check_fact1(r, c)), 0);
}

TEST(PathChecksTest, Fact1GradientStepWithLgHoldsOnThePathAndFailsWithAnUnderstatedLg) {
  const auto& r = ring_run();
  auto c = paper_constants(r);
  const auto s = summarize(check_fact1_gradient_lipschitz(r, c));
  EXPECT_EQ(s.evaluated, 12 * 5);
  EXPECT_EQ(s.violations, 0) << s.worst.witness;
  c.L_g *= 1e-3;
  EXPECT_GT(violations(check_fact1_gradient_lipschitz(r, c)), 0);
}

// ------------------------------------------------------------------ eq Y3, Error Y
TEST(PathChecksTest, ErrorYIsNotApplicableAtTheSuiteStepSizeAndHoldsInsideItsCondition) {
  const auto& r = ring_run();
  const auto c = paper_constants(r);
  EXPECT_EQ(check_error_y_condition(r, c).verdict, Verdict::Fails);
  const auto na = check_error_y(r, c, false);
  ASSERT_EQ(na.size(), 1u);
  EXPECT_EQ(na[0].verdict, Verdict::NotApplicable);
  EXPECT_EQ(violations(check_error_y(r, c, true)), 0);  // informative: holds outside the condition too
  EXPECT_EQ(violations(check_y3(r, c)), 0);
  // rho = 1 exactly (mutation ace65519, < to <=, survived without it): 1/(1-rho^2) is undefined, so
  // even the informative evaluation outside the condition is not applicable, never a verdict.
  auto at_one = c;
  at_one.rho = 1.0;
  const auto one = check_error_y(r, at_one, true);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].verdict, Verdict::NotApplicable);
  const auto e = inside_condition_ensemble(5, 2, false);
  for (const auto& ri : e.runs) {
    const auto ci = paper_constants(ri);
    EXPECT_EQ(check_error_y_condition(ri, ci).verdict, Verdict::Holds);
    const auto res = check_error_y(ri, ci, false);
    EXPECT_EQ(count_verdict(res, Verdict::NotApplicable), 0);
    EXPECT_EQ(violations(res), 0) << summarize(res).worst.witness;
    EXPECT_EQ(res[0].label, "Error Y");
  }
}

TEST(PathChecksTest, Y3AndErrorYFailWithUnderstatedConstants) {
  // beta = 0 and Phi = 0: the right side of eq Y3 is (1+rho^2)/2 ||y^{t+1} - ..||^2 while the
  // exact conditional error carries sum_i D_ii tr Cov(v_i^{t+1}) > 0.
  const auto& r = ring_run_beta0();
  auto c = paper_constants(r);
  EXPECT_EQ(violations(check_y3(r, c)), 0);
  c.Phi2 = 0;
  EXPECT_GT(violations(check_y3(r, c)), 0);
  EXPECT_GT(violations(check_error_y(r, c, true)), 0);
}

// ------------------------------------------------------------------ Lemma 6 of Xin
TEST(PathChecksTest, Lemma6HoldsOnEqualitySequencesAndIsTightForGeometricOnes) {
  // a_t = q^t a_0 (b = c = d = 0): sum_{t<=T} a_t = a_0 (1 - q^{T+1})/(1-q) -> a_0/(1-q).
  const int N = 200;
  const auto s = lemma6_equality_sequences(std::vector<double>(N + 1, 0.0), std::vector<double>(N + 1, 0.0), 1.0, 0.0,
                                           0.5, 0.0, false);
  const auto res = check_lemma6a(s);
  EXPECT_EQ(violations(res), 0);
  EXPECT_EQ(res.back().verdict, Verdict::Tight);
  const auto sb = lemma6_equality_sequences(std::vector<double>(N + 1, 1.0), std::vector<double>(N + 1, 0.0), 0.0, 2.0,
                                            0.9, 0.5, true);
  EXPECT_EQ(violations(check_lemma6b(sb)), 0);
  EXPECT_GT(summarize(check_lemma6b(sb)).worst_ratio, 0.9);
}

TEST(PathChecksTest, Lemma6FailsWhenThePremiseIsViolated) {
  auto s =
      lemma6_equality_sequences(std::vector<double>(11, 1.0), std::vector<double>(11, 0.5), 1.0, 1.0, 0.6, 0.1, false);
  s.a[5] += 50;  // a_5 above the recursion
  EXPECT_FALSE(lemma6a_premise(s, 1e-12));
  ASSERT_EQ(check_lemma6a(s).size(), 1u);
  EXPECT_EQ(check_lemma6a(s)[0].verdict, Verdict::NotApplicable);  // as stated
  EXPECT_GT(violations(check_lemma6a(s, false)), 0);               // the conclusion fails
  auto q =
      lemma6_equality_sequences(std::vector<double>(11, 1.0), std::vector<double>(11, 0.5), 1.0, 1.0, 1.5, 0.1, false);
  EXPECT_FALSE(lemma6a_premise(q, 1e-12));  // q >= 1
  EXPECT_GT(violations(check_lemma6a(q, false)), 0);
  auto b =
      lemma6_equality_sequences(std::vector<double>(11, 1.0), std::vector<double>(11, 0.0), 0.0, 1.0, 0.6, 0.1, true);
  b.a[6] += 50;
  EXPECT_FALSE(lemma6b_premise(b, 1e-12));
  EXPECT_GT(violations(check_lemma6b(b, false)), 0);
}

TEST(PathChecksTest, Lemma6OnTheRecordedConsensusErrors) {
  const auto& r = ring_run();
  const auto c = paper_constants(r);
  const auto a = check_lemma6_on_run(r, c, false), b = check_lemma6_on_run(r, c, true);
  EXPECT_EQ(count_verdict(a, Verdict::NotApplicable), 0);  // the premise (eq tmp1) holds pathwise
  EXPECT_EQ(count_verdict(b, Verdict::NotApplicable), 0);  // the premise (eqErrorX) holds pathwise
  EXPECT_EQ(violations(a), 0);
  EXPECT_EQ(violations(b), 0);
  auto bad = c;
  bad.mu_F = 1e3 * c.mu_F;         // overstated mu_F: the premise (eqErrorX) no longer holds on the run
  bad.kappa_F = bad.G / bad.mu_F;  // kappa_F is a field of its own: keep it consistent
  EXPECT_EQ(check_lemma6_on_run(r, bad, false)[0].verdict, Verdict::NotApplicable);
  EXPECT_EQ(check_lemma6_on_run(r, bad, true)[0].verdict, Verdict::NotApplicable);
}

// ------------------------------------------------------------------ accumulated errors
TEST(PathChecksTest, AccumulatedErrorsOutsideAndInsideTheirConditions) {
  Ensemble e;
  e.description = "tiny ring ensemble, eta = 0.05";
  for (int k = 0; k < 6; ++k)
    e.runs.push_back(make_run_instance(path_models(5), test::ring_W(5),
                                       opts(0.05, 0.2, 6, derive_seed(31, static_cast<std::uint64_t>(k))),
                                       test::random_theta(3, 6), "tiny ring #" + std::to_string(k)));
  const auto c = ensemble_constants(e);
  const auto y = check_error_accumulated_y(e, c, true);
  EXPECT_EQ(y[0].verdict, Verdict::Fails);  // the step-size condition
  EXPECT_EQ(y[1].verdict, Verdict::NotApplicable);
  for (std::size_t k = 2; k < y.size(); ++k) EXPECT_NE(y[k].verdict, Verdict::Fails) << y[k].witness;
  const auto x = check_accumulated_error_x(e, c, true);
  EXPECT_EQ(x[0].verdict, Verdict::Fails);
  EXPECT_EQ(x[1].verdict, Verdict::NotApplicable);
  for (const auto& r : e.runs) EXPECT_EQ(violations(check_accumulated_error_x_pathwise(r, paper_constants(r))), 0);
  // Inside the condition (eta ~ 1e-6 here).
  const auto in = inside_condition_ensemble(6, 4, false);
  const auto ci = ensemble_constants(in);
  const auto yi = check_error_accumulated_y(in, ci, false);
  EXPECT_EQ(yi[0].verdict, Verdict::Holds);
  ASSERT_EQ(yi.size(), 3u);
  // The condition's beta < 1, at its boundary (mutation ffb22560, < to <=, survived without it):
  // beta = 1 fails it, beta = 0.999 does not (the recorded runs are unchanged; only the option read).
  for (double beta : {1.0, 0.999}) {
    auto edge = in;
    for (auto& r : edge.runs) r.options.momentum = beta;
    EXPECT_EQ(check_error_accumulated_y(edge, ci, false)[0].verdict == Verdict::Fails, beta == 1.0) << beta;
  }
  EXPECT_NE(yi[1].verdict, Verdict::Fails);
  // Negative control: nubar^2 and Phi understated to 0 leave A_1 = 4 rho^2/(1-rho^2) ||gradtilde V(theta^0)||^2,
  // which does not cover the sampling noise of y^1..y^T.
  auto bad = ci;
  bad.nubar2_path = 0;
  bad.nubar2_Cg = 0;
  bad.Phi2 = 0;
  const auto yz = check_error_accumulated_y(in, bad, true);
  EXPECT_GT(yz.back().ratio, 0.5);  // what is left of the bound is of the size of the tracking errors
  bad.rho = 0;                      // and with rho understated to 0, A_1 = 0 (R = 16: the sums are heavy-tailed)
  const auto yb = check_error_accumulated_y(inside_condition_ensemble(6, 16, false), bad, true);
  EXPECT_EQ(yb.back().verdict, Verdict::Fails)
      << yb.back().witness << " lhs " << yb.back().lhs << " rhs " << yb.back().rhs << " ci " << yb.back().ci_low << " "
      << yb.back().ci_high << " " << yb.back().label;
}

TEST(PathChecksTest, A1ByHand) {
  // n = 2, rho = 1/2, nubar^2 = 1, T = 3, beta = 1/2, B = 2, ||gradtilde V(theta^0)||^2 = 4:
  // 4/3 + 256/3 + 256/9 + 256/3 + 16/3 = 1852/9 (a handful of roundings: 1e-14 relative).
  PaperConstants c;
  c.n = 2;
  c.rho = 0.5;
  EXPECT_NEAR(accumulated_A1(c, 1.0, 3, 0.5, 2, 4.0), 1852.0 / 9, 1e-14 * 206);
  // The conditions by hand: eta bound of Error Y with mu_F = 0.1, rho = 1/2, Phi = 10.
  c.mu_F = 0.1;
  c.Phi2 = 100;
  RunInstance r;
  r.options.step_size = 0.1 * 0.75 / (24 * std::sqrt(2.0) * 10);
  r.options.momentum = 0.5;
  EXPECT_EQ(check_error_y_condition(r, c).verdict, Verdict::Holds);
  r.options.step_size = std::nextafter(r.options.step_size, 1.0);
  EXPECT_EQ(check_error_y_condition(r, c).verdict, Verdict::Fails);
  c.L = 0;
  c.kappa_F = 1;
  const double bx = 0.1 * std::pow(0.75, 3) / std::sqrt(1632000 * 100.0);
  EXPECT_EQ(check_accumulated_x_condition(0.999 * bx, c, "x").verdict, Verdict::Holds);
  EXPECT_EQ(check_accumulated_x_condition(bx * 1.001, c, "x").verdict, Verdict::Fails);
}

TEST(PathChecksTest, AccumulatedErrorXPathwiseFailsWithAnOverstatedMuF) {
  const auto& r = ring_run();
  auto c = paper_constants(r);
  c.mu_F *= 1e3;
  EXPECT_GT(violations(check_accumulated_error_x_pathwise(r, c)), 0);
}

// ------------------------------------------------------------------ Lemma 8 of Jiang
TEST(PathChecksTest, RecursionIdentityByJointEnumerationAndSwappedRatio) {
  // n = 2 agents on tiny models (S = 2, A = 2, H = 2): 32 trajectories each, 1024 joint.
  const auto m = path_models(2, 2, 2, 2);
  Eigen::MatrixXd th(4, 2), th1(4, 2), v(4, 2);
  const auto a = test::random_theta(21, 8), b = test::random_theta(22, 8), w = test::random_theta(23, 8, 3.0);
  for (int k = 0; k < 8; ++k) {
    th(k % 4, k / 4) = a[static_cast<std::size_t>(k)];
    th1(k % 4, k / 4) = a[static_cast<std::size_t>(k)] + 0.4 * b[static_cast<std::size_t>(k)];
    v(k % 4, k / 4) = w[static_cast<std::size_t>(k)];
  }
  for (double beta : {0.0, 0.3, 1.0}) {
    const double lhs = enumerated_next_mean_error(m, th, th1, v, beta, 0.0, ImportanceRatio::Paper);
    const double rhs = recursion_identity_rhs(m, th, th1, v, beta, 0.0);
    // Enumeration sums of ~1e3 terms vs moment DPs: 1e-12 relative.
    EXPECT_NEAR(lhs, rhs, 1e-12 * (lhs + rhs)) << "beta " << beta;
    const double swapped = enumerated_next_mean_error(m, th, th1, v, beta, 0.0, ImportanceRatio::Swapped);
    if (beta < 1) {
      EXPECT_GT(std::abs(swapped - rhs), 1e-6 * rhs) << "beta " << beta;  // the swapped ratio breaks it
    }
  }
}

TEST(PathChecksTest, RecursionIdentityAndBoundOnARun) {
  const auto& r = ring_run();
  const auto c = paper_constants(r);
  const auto id = summarize(check_v_recursion_identity(r));
  EXPECT_EQ(id.evaluated, 12);
  EXPECT_EQ(id.violations, 0) << id.worst.witness;
  EXPECT_EQ(violations(check_v_recursion_bound(r, c)), 0);
  // Negative control: the bound with Phi and nubar understated to 0 fails at beta = 0
  // (then the right side is ||ebar^t||^2 and the innovation variance is positive).
  auto bad = paper_constants(ring_run_beta0());
  EXPECT_EQ(violations(check_v_recursion_bound(ring_run_beta0(), bad)), 0);
  bad.Phi2 = 0;
  EXPECT_GT(violations(check_v_recursion_bound(ring_run_beta0(), bad)), 0);
  // The identity on a corrupted instance (v^t replaced by v^t + 1): the run's recorded trace
  // covariances no longer belong to the stated v^t... the mean part still satisfies the
  // recursion (the mean identity is linear in v^t), so instead corrupt the recorded covariance.
  RunInstance corrupt = r;
  corrupt.states[3].exact.agent(0, 4) *= 2;
  EXPECT_GT(summarize(check_v_recursion_identity(corrupt)).violations, 0);
}

TEST(PathChecksTest, LemmaEightMonteCarloHoldsAndFailsWithUnderstatedConstants) {
  Ensemble e;
  e.description = "tiny ring ensemble, eta = 0.05";
  for (int k = 0; k < 6; ++k)
    e.runs.push_back(make_run_instance(path_models(5), test::ring_W(5),
                                       opts(0.05, 0.2, 6, derive_seed(41, static_cast<std::uint64_t>(k))),
                                       test::random_theta(3, 6), "tiny ring #" + std::to_string(k)));
  const auto c = ensemble_constants(e);
  for (const auto& x : check_v1(e, c)) EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
  for (const auto& x : check_v2(e, c)) EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
  for (const auto& x : check_fact1_mc(e, c)) EXPECT_NE(x.verdict, Verdict::Fails) << x.witness;
  auto bad = c;
  bad.nubar2_path = 0;
  bad.nubar2_Cg = 0;
  bad.Phi2 = 0;
  EXPECT_EQ(check_v1(e, bad)[0].verdict, Verdict::Fails);
  EXPECT_EQ(check_v2(e, bad)[0].verdict, Verdict::Fails);
  // fact 1 unconditional with Phi understated to 0 at beta = 0: the right side is 0.
  Ensemble e0;
  e0.description = "tiny ring ensemble, eta = 0.05, beta = 0";
  for (int k = 0; k < 40; ++k)  // heavy-tailed sums (importance weights): R = 16 does not resolve them
    e0.runs.push_back(make_run_instance(path_models(5), test::ring_W(5),
                                        opts(0.05, 0.0, 4, derive_seed(43, static_cast<std::uint64_t>(k))),
                                        test::random_theta(3, 6), "tiny ring beta 0 #" + std::to_string(k)));
  auto bad0 = ensemble_constants(e0);
  EXPECT_NE(check_fact1_mc(e0, bad0)[0].verdict, Verdict::Fails);
  bad0.L_g = 0;
  bad0.C_omega2 = 0;
  const auto f0 = check_fact1_mc(e0, bad0)[0];
  EXPECT_EQ(f0.verdict, Verdict::Fails) << f0.lhs << " " << f0.rhs << " " << f0.ci_low << " " << f0.ci_high;
}

}  // namespace
}  // namespace mdnpg::proofs_checks
