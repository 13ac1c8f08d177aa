// The assumption group (Assumptions 2.1-2.6, Lemma 1 (i), (ii), Lemma 2) on fixed instances: what
// each check shows (holds, or the finding where the paper is wrong, asserted explicitly), and a
// negative control per statement (a broken premise or a wrong constant must make the check fail).
#include <gtest/gtest.h>

#include <limits>

#include <algorithm>
#include <iostream>

#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/random.hpp"
#include "support/common.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"
#include "support/agents.hpp"

namespace mdnpg::proofs_checks {
namespace {

using test::tiny_agent_models;

/// One paper-conforming tiny run (ring of 5, damped Fisher eps = 0.1), built once.
const RunInstance& run() {
  static const RunInstance r = [] {
    core::MdnpgOptions o;
    o.iterations = 12;
    o.step_size = 0.05;
    o.seed = 8;
    o.preconditioner.damping = 0.1;
    return make_run_instance(tiny_agent_models(5), test::ring_W(5), o, test::random_theta(3, 6), "tiny ring");
  }();
  return r;
}

ProbeOptions probes() {
  ProbeOptions p;
  p.seed = 11;
  return p;
}

/// The results whose equation contains `part`.
std::vector<CheckResult> only(const std::vector<CheckResult>& all, const std::string& part) {
  std::vector<CheckResult> out;
  for (const auto& r : all)
    if (r.equation.find(part) != std::string::npos) out.push_back(r);
  return out;
}
CheckSummary sum(const std::vector<CheckResult>& all, const std::string& part) {
  const auto s = summarize(only(all, part));
  std::cout << "[" << s.label << " | " << part << "] n=" << s.evaluated << " violations=" << s.violations
            << " worst ratio=" << s.worst_ratio << " verdict=" << to_string(s.verdict) << "\n";
  return s;
}

// ---------------------------------------------------------------- assumption 6
TEST(AssumptionChecks, Assumption6HoldsOnTheRingAndRhoBelowOne) {
  const auto res = check_assumption_6(test::ring_W(5), "ring 5");
  ASSERT_EQ(res.size(), 5u);
  for (const auto& r : res) EXPECT_EQ(r.verdict == Verdict::Fails, false) << r.equation << " " << r.witness;
  EXPECT_NEAR(res[4].lhs, 1.0 / 3 + 2.0 / 3 * std::cos(2 * M_PI / 5), 1e-14);
}

TEST(AssumptionChecks, Assumption6DoublyStochasticDoesNotImplyRhoBelowOne) {
  // Finding: W = I, a permutation and a zero-diagonal bipartite W are doubly stochastic and
  // nonnegative, yet rho = 1: the derived claim `def rho` fails.
  Eigen::MatrixXd perm = Eigen::MatrixXd::Zero(4, 4), bip(4, 4);
  for (int i = 0; i < 4; ++i) perm(i, (i + 1) % 4) = 1;
  bip << 0, 0, .5, .5, 0, 0, .5, .5, .5, .5, 0, 0, .5, .5, 0, 0;
  Eigen::MatrixXd cycle_adj = perm + perm.transpose();
  for (const auto& [W, adj, name] : std::vector<std::tuple<Eigen::MatrixXd, Eigen::MatrixXd, std::string>>{
           {Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Zero(4, 4), "I"},
           {perm, cycle_adj, "cyclic permutation"},
           {bip, (bip.array() > 0).cast<double>().matrix(), "K_{2,2} zero diagonal"}}) {
    const auto res = check_assumption_6(W, name, &adj);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NE(res[k].verdict, Verdict::Fails) << name << ": " << res[k].equation;
    EXPECT_EQ(res[4].verdict, Verdict::Fails) << name;
    EXPECT_NEAR(res[4].lhs, 1.0, 1e-14) << name;
  }
}

TEST(AssumptionChecks, Assumption6NegativeControls) {
  // Row-stochastic only: the column sums fail and the rho claim is not applicable.
  Eigen::MatrixXd row(3, 3);
  row << .5, .5, 0, .5, .5, 0, 0, .5, .5;
  auto res = check_assumption_6(row, "row-stochastic only");
  EXPECT_NE(res[0].verdict, Verdict::Fails);
  EXPECT_EQ(res[1].verdict, Verdict::Fails);
  EXPECT_EQ(res[3].verdict, Verdict::Fails);  // (2,1) > 0 but (1,2) = 0: not an undirected support
  EXPECT_EQ(res[4].verdict, Verdict::NotApplicable);
  // The sums' tolerance n u at its boundary (mutation c9a6b319, <= to <, survived without it): a
  // 1 x 1 W = 1 - u has |sum - 1| = u = n u exactly, so it counts as doubly stochastic and the rho
  // claim is evaluated; W = 1 - 2u is beyond the tolerance and the claim is not applicable.
  const double u = std::numeric_limits<double>::epsilon() / 2;
  EXPECT_NE(check_assumption_6(Eigen::MatrixXd::Constant(1, 1, 1 - u), "1 - u")[4].verdict, Verdict::NotApplicable);
  EXPECT_EQ(check_assumption_6(Eigen::MatrixXd::Constant(1, 1, 1 - 2 * u), "1 - 2u")[4].verdict,
            Verdict::NotApplicable);
  // A negative entry (still doubly stochastic).
  Eigen::MatrixXd neg(2, 2);
  neg << 1.25, -0.25, -0.25, 1.25;
  res = check_assumption_6(neg, "negative entry");
  EXPECT_EQ(res[2].verdict, Verdict::Fails);
  // A weight off the graph's edges: the ring's W against a path adjacency missing edge (0, 4).
  Eigen::MatrixXd adj = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i + 1 < 5; ++i) adj(i, i + 1) = adj(i + 1, i) = 1;
  res = check_assumption_6(test::ring_W(5), "ring vs path", &adj);
  EXPECT_EQ(res[3].verdict, Verdict::Fails);
}

// ---------------------------------------------------------------- assumption 0
TEST(AssumptionChecks, Assumption0BoundedValueAndBracket) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_assumption_0(r, c);
  EXPECT_EQ(sum(res, "|V(theta)|").violations, 0);
  EXPECT_EQ(sum(res, "bracket").violations, 0);
  EXPECT_EQ(sum(res, "V*_upper").violations, 0);
  const auto b = delta_bracket(r);
  EXPECT_LE(b.v_star_lower, b.v_star_upper);
  EXPECT_NEAR(b.delta_upper - b.delta_lower, b.v_star_upper - b.v_star_lower, 1e-14);
  EXPECT_NEAR(b.value_at_mean0, r.records[0].value_at_mean, 1e-12);
  EXPECT_EQ(b.lower_source, "best deterministic stationary policy");  // 2^3 policies beat a 12-step run
  std::cout << "V* in [" << b.v_star_lower << ", " << b.v_star_upper << "], Delta in [" << b.delta_lower << ", "
            << b.delta_upper << "]\n";
}

TEST(AssumptionChecks, Assumption0DynamicProgrammes) {
  // H = 1: the non-stationary optimum is max_a rbar(s, a) averaged under rho0, which a
  // deterministic stationary policy attains: both routes agree. For H > 1 the DP dominates every
  // deterministic and every softmax policy.
  const auto m1 = test::random_tiny_mdp(41, {.S = 3, .A = 3, .H = 1, .gamma = 0.9});
  double direct = 0;
  for (int s = 0; s < 3; ++s) {
    double best = -INFINITY;
    for (int a = 0; a < 3; ++a) best = std::max(best, m1.expected_reward(s, a));
    direct += m1.initial_distribution()[static_cast<std::size_t>(s)] * best;
  }
  EXPECT_NEAR(nonstationary_optimum(m1), direct, 1e-15);
  EXPECT_NEAR(best_deterministic_stationary({m1}), direct, 1e-15);
  const auto m = test::random_tiny_mdp(42, {.S = 3, .A = 2, .H = 5, .gamma = 0.8});
  EXPECT_GE(nonstationary_optimum(m) + 1e-14, best_deterministic_stationary({m}));
  const auto par = tabular::SoftmaxParametrization::tabular(3, 2);
  for (std::uint64_t k = 0; k < 5; ++k)
    EXPECT_LE(global_value({m}, *par, test::random_theta(k, 6, 5.0)), nonstationary_optimum(m) + 1e-14);
  EXPECT_TRUE(std::isnan(best_deterministic_stationary({m}, 4)));  // 2^3 > 4 policies: refused
}

TEST(AssumptionChecks, Assumption0NegativeControls) {
  const auto& r = run();
  auto c = paper_constants(r);
  c.R *= 0.01;  // a wrong reward range: the bound R(1-gamma^H)/(1-gamma) is exceeded
  EXPECT_GT(summarize(check_assumption_0(r, c)).violations, 0);
  auto b = delta_bracket(r);
  b.v_star_lower = b.v_star_upper + 0.5;  // a lower bound above the upper one
  b.delta_lower = b.v_star_lower - b.value_at_mean0;
  auto res = check_v_star_bracket(b, 1e9, "corrupted", dp_chain(r));
  EXPECT_EQ(res[0].verdict, Verdict::Fails);
  res = check_v_star_bracket(b, 0.5 * std::abs(b.v_star_upper), "bound too small", dp_chain(r));
  EXPECT_EQ(res[1].verdict, Verdict::Fails);
}

TEST(AssumptionChecks, Assumption0SharedDynamicsUsesTheAveragedRewardDp) {
  // Two agents on one dynamics with opposite rewards: the averaged reward is 0, so V* = 0, while
  // (1/n) sum_i V_i^* > 0. The tighter bound is used, and both dominate every policy.
  const auto m0 = test::random_tiny_mdp(51, {.S = 3, .A = 2, .H = 3, .gamma = 0.9});
  std::vector<double> neg = m0.entry_rewards();
  for (auto& x : neg) x = -x;
  core::AgentModels m;
  m.mdps = {m0, m0.with_rewards(neg, "negated")};
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  core::MdnpgOptions o;
  o.iterations = 2;
  o.preconditioner.damping = 0.1;
  Eigen::MatrixXd W(2, 2);
  W << .5, .5, .5, .5;
  const auto r = make_run_instance(m, W, o, std::vector<double>(6, 0.0), "opposite rewards");
  const auto b = delta_bracket(r);
  EXPECT_NEAR(b.v_star_upper, 0.0, 1e-15);
  EXPECT_NE(b.upper_source.find("averaged reward"), std::string::npos);
  EXPECT_GT(0.5 * (nonstationary_optimum(m.mdps[0]) + nonstationary_optimum(m.mdps[1])), 0.1);
  EXPECT_EQ(summarize(check_assumption_0(r, paper_constants(r))).violations, 0);
}

// ---------------------------------------------------------------- assumption 1
TEST(AssumptionChecks, Assumption1ScoresAndHessians) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_assumption_1(r, c, probes());
  const auto s = sum(res, "grad log pi");
  const auto h = sum(res, "Hess log pi");
  EXPECT_EQ(s.violations + h.violations, 0);
  // On the path: below the sup; probes with |theta| up to 100 approach G.
  const double path_max = sum(res, "G (iterates)").worst_ratio;
  EXPECT_LT(path_max, 1.0);
  EXPECT_GT(sum(res, "G (probes)").worst_ratio, 0.999);
  EXPECT_GT(s.worst_ratio, 0.999);
  // Two actions at the uniform policy attain M = 1/2 exactly: diag(1/2) - (1/4) J has eigenvalue 1/2.
  const auto e = score_extremes(tabular::tabular_softmax(3, 2, std::vector<double>(6, 0.0)));
  EXPECT_NEAR(e.hess_norm, 0.5, 1e-15);
  EXPECT_NEAR(e.score_norm2, 0.5, 1e-15);
  // Product policy: G = 2 per block; the score of a joint action adds the blocks.
  const auto prod = tabular::SoftmaxParametrization::product(2, {2, 3});
  std::vector<double> big(static_cast<std::size_t>(prod->num_params()), 0.0);
  big[0] = 60;  // agent 1 deterministic on action 0 in state 0
  big[4] = 60;  // agent 2 (offset 4, s = 0) deterministic on action 0
  const auto ep = score_extremes(tabular::SoftmaxPolicy<double>(prod, big));
  EXPECT_GT(ep.score_norm2, 3.99);
  EXPECT_LE(ep.score_norm2, 4.0);
  EXPECT_LE(ep.hess_norm, 0.5 + 1e-15);
}

TEST(AssumptionChecks, Assumption1NegativeControls) {
  const auto& r = run();
  auto c = paper_constants(r);
  c.G = 1.0;  // below the sup 2: large-norm probes exceed it
  EXPECT_GT(summarize(only(check_assumption_1(r, c, probes()), "grad log pi")).violations, 0);
  c = paper_constants(r);
  c.M = 0.2;  // two actions near uniform: Hess norm close to 1/2
  EXPECT_GT(summarize(only(check_assumption_1(r, c, probes()), "Hess log pi")).violations, 0);
}

// ---------------------------------------------------------------- assumption 5
TEST(AssumptionChecks, Assumption5PathLocalHoldsGlobalSupIsInfinite) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_assumption_5(r, c);
  const auto path = sum(res, "path:");
  EXPECT_EQ(path.violations, 0);
  EXPECT_NEAR(path.worst_ratio, 1.0, 1e-9);  // W_omega_path is the max of the same pairs: tight by definition
  EXPECT_EQ(path.evaluations(Evidence::Consistency), path.evaluated);  // so it is not support
  const auto& g = res.back();
  EXPECT_EQ(g.verdict, Verdict::Fails) << g.witness;
  EXPECT_EQ(g.evidence, Evidence::Independent);
  EXPECT_NE(g.witness.find("it passes every finite W"), std::string::npos) << g.witness;
  EXPECT_GE(g.lhs, 2 * c.W_omega_path);  // the certified bound, at the s where it passes 2 W
  // ... found by bisection: the bound there is the level itself, max(2 W, 1), to the bisection's
  // 60 halvings (relative 1e-9 covers the s-to-bound amplification e^{H ds}) (mutation 3b05fafb)
  const double level = std::max(2 * c.W_omega_path, 1.0);
  EXPECT_NEAR(g.lhs, level, 1e-9 * level) << g.witness;
  std::cout << "assumption 5 global witness: " << g.witness << "\n";
  // The exact Var by B7 equals the enumeration's (independent route).
  const auto& par = *r.models.parametrization;
  const auto th = test::random_theta(5, 6), tt = test::random_theta(6, 6);
  tabular::EnumerationRequest req;
  req.omega_powers = {2.0};
  const tabular::SoftmaxPolicy<double> p(r.models.parametrization, th), q(r.models.parametrization, tt);
  const auto en = tabular::enumerate_trajectories(r.models.mdps[0], p, req, &q);
  EXPECT_NEAR(omega_variance(r.models.mdps[0], par, th, tt), en.omega_moments[0] - 1, 1e-12 * en.omega_moments[0]);
}

// The certified lower bound of the global part is below the exact E[omega^2] of an independent
// route (enumeration of every trajectory) at random pairs and along the check's direction, and it
// grows without bound along it. Negative control: one decision too many overshoots the enumeration
// (the bound is tight enough to tell the decision count).
TEST(AssumptionChecks, Assumption5CertifiedLowerBoundIsBelowTheEnumeratedMoment) {
  const auto& r = run();
  const auto& mdp = r.models.mdps[0];
  const auto& par = *r.models.parametrization;
  tabular::EnumerationRequest req;
  req.omega_powers = {2.0};
  auto enumerated = [&](const std::vector<double>& th, const std::vector<double>& tt) {
    const tabular::SoftmaxPolicy<double> p(r.models.parametrization, th), q(r.models.parametrization, tt);
    return tabular::enumerate_trajectories(mdp, p, req, &q).omega_moments[0];
  };
  // exp of a sum of 2 H logs: relative rounding 4 H u (plus the enumeration's sum over at most
  // (S A)^H trajectories: 2 H u per term); 1e-12 covers both for H = 4 with room.
  for (int k = 0; k < 4; ++k) {
    const auto th = test::random_theta(50 + k, 6), tt = test::random_theta(60 + k, 6);
    const double lb = std::exp(log_omega_second_moment_lower_bound(par, th, tt, mdp.horizon()));
    EXPECT_LE(lb, enumerated(th, tt) * (1 + 1e-12)) << k;
  }
  const auto base = test::random_theta(3, 6);
  std::vector<double> th = base;
  for (int x = 0; x < par.num_states(); ++x) th[static_cast<std::size_t>(x * par.num_actions())] -= 8.0;
  const double lb = std::exp(log_omega_second_moment_lower_bound(par, th, base, mdp.horizon()));
  const double m2 = enumerated(th, base);
  EXPECT_LE(lb, m2 * (1 + 1e-12));
  EXPECT_GT(lb, 1e8);  // e^{8 H} scale: the bound itself is unbounded in s
  EXPECT_GT(std::exp(log_omega_second_moment_lower_bound(par, th, base, mdp.horizon() + 1)), m2);
}

TEST(AssumptionChecks, Assumption5NegativeControl) {
  const auto& r = run();
  auto c = paper_constants(r);
  c.W_omega_path *= 0.5;  // a constant below the realised max
  EXPECT_GT(summarize(only(check_assumption_5(r, c), "path:")).violations, 0);
}

// ---------------------------------------------------------------- assumption 3
TEST(AssumptionChecks, Assumption3VarianceBoundedByCg2) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_assumption_3(r, c, c.C_g, probes());
  EXPECT_EQ(sum(res, "recomputed").violations, 0);
  const auto p = sum(res, "path:");
  const auto q = sum(res, "random search");
  EXPECT_EQ(p.violations + q.violations, 0);
  EXPECT_EQ(p.verdict, Verdict::Vacuous);  // C_g^2 is >= 1000 x the path variance
  std::cout << "assumption 3 random-search witness: " << q.worst.witness << "\n";
}

TEST(AssumptionChecks, Assumption3NegativeControl) {
  // C_g computed with a too small horizon: H' = 1 (one step, no discount sum): C_g' = sqrt(G) R.
  const auto& r = run();
  const auto c = paper_constants(r);
  const double Cg_short = std::sqrt(c.G) * (c.R + std::abs(c.baseline));
  EXPECT_GT(summarize(only(check_assumption_3(r, c, Cg_short, probes()), "path:")).violations, 0);
}

// ---------------------------------------------------------------- assumption 4
TEST(AssumptionChecks, Assumption4UndampedFisherIsSingularDampedMeetsEps) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_assumption_4(r, c.mu_F, r.options.preconditioner.damping);
  const auto und = sum(res, "F undamped");
  EXPECT_EQ(und.violations, und.evaluated);  // finding: lambda_min(F) = 0 at every iterate and agent
  EXPECT_EQ(sum(res, "F_i v = 0").violations, 0);
  const auto dam = sum(res, "(damped)");
  EXPECT_EQ(dam.violations, 0);
  EXPECT_EQ(dam.verdict, Verdict::Tight);  // mu_F = eps exactly, since lambda_min(F) = 0
  // Recorded lambda_min of the run agrees (at rounding level).
  for (const auto& st : r.states) EXPECT_LT(std::abs(st.exact.agent.col(0).maxCoeff()), 1e-14);
}

TEST(AssumptionChecks, Assumption4NegativeControl) {
  const auto& r = run();
  const double eps = r.options.preconditioner.damping;
  EXPECT_EQ(summarize(only(check_assumption_4(r, 2 * eps, eps), "(damped)")).violations,
            static_cast<int>(r.states.size() * 5));
}

// The null-vector residual is evidence, not a constant 0: for a log-linear policy whose features
// do not sum to a constant over the support, the indicator of the support is no null vector of F
// and the residual is of the size of F (mutation fa6787fc reported min instead of max, always 0).
TEST(AssumptionChecks, Assumption4NullVectorResidualIsNonzeroWithoutTheSoftmaxSymmetry) {
  const auto& mdp = run().models.mdps[0];
  std::vector<double> features(static_cast<std::size_t>(mdp.num_states() * mdp.num_actions() * 2));
  Rng rng(17);
  for (auto& f : features) f = rng.uniform(-1, 1);
  const auto par = tabular::SoftmaxParametrization::log_linear(mdp.num_states(), mdp.num_actions(), 2, features);
  const tabular::SoftmaxPolicy<double> pol(par, {0.3, -0.2});
  const auto [lmin, lmax] = fisher_eigen_range(mdp, pol);
  EXPECT_GT(lmin, 0.0);  // no null vector at all
  EXPECT_GT(fisher_null_residual(mdp, pol), 1e-3 * lmax);
  // and the tabular softmax residual is at rounding level (the identity the check states)
  const auto& r = run();
  const tabular::SoftmaxPolicy<double> tab(r.models.parametrization, test::random_theta(3, 6));
  EXPECT_LE(fisher_null_residual(mdp, tab), 64 * test::kU);
}

// The null-vector identity's tolerance 8 A u lambda_max is what a wide action space needs: with
// A = 64 each entry of F v sums 64 rounded terms, and the residual exceeds u lambda_max / 8 (the
// allowance of mutation afcdd63e, 8/A u lambda_max) while staying within the derived one.
TEST(AssumptionChecks, Assumption4NullVectorToleranceCoversAWideActionSpace) {
  core::AgentModels m;
  m.mdps.push_back(test::random_tiny_mdp(23, {.S = 3, .A = 64, .H = 4}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 64);
  core::MdnpgOptions o;
  o.iterations = 2;
  o.step_size = 0.05;
  o.seed = 3;
  o.preconditioner.damping = 0.1;
  const auto r = make_run_instance(m, Eigen::MatrixXd::Identity(1, 1), o, test::random_theta(9, 3 * 64), "A = 64");
  std::vector<CheckResult> null_identity;
  for (const auto& x : check_assumption_4(r, 0.1, 0.1))
    if (x.equation.rfind("F_i v = 0", 0) == 0) null_identity.push_back(x);
  const auto s = summarize(null_identity);
  EXPECT_EQ(s.violations, 0) << s.worst.witness;
  double worst = 0;
  for (const auto& x : null_identity) worst = std::max(worst, x.lhs / (x.tolerance / (8.0 * 64)));  // in u lambda_max
  EXPECT_GT(worst, 1.0 / 8) << "the residual in units of u lambda_max";
}

// ---------------------------------------------------------------- lemma 1 (i)
TEST(AssumptionChecks, Lemma1iSmoothnessHoldsAndIsVacuous) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_lemma_1_i(r, c.L, probes());
  const auto h = sum(res, "Hess V(theta)||_2 <= L");
  const auto hj = sum(res, "max_j");
  const auto g = sum(res, "grad V(x)");
  EXPECT_EQ(h.violations + hj.violations + g.violations, 0);
  EXPECT_LT(hj.worst_ratio, 1e-2);  // L overestimates the curvature by more than 100x here
}

// At each iterate the statement's ||Hess V|| is the largest over the agents' copies (mutation
// ad86ad15, max to min, survived without it: the iterate rows then read 0 and the probes alone
// set the worst ratio). At t = 0 every copy is theta^0.
TEST(AssumptionChecks, Lemma1iIterateRowsCarryTheLargestHessianOverTheCopies) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const double at0 = value_hessian_norm(r.models.mdps, *r.models.parametrization, r.theta0);
  int rows = 0;
  for (const auto& x : check_lemma_1_i(r, c.L, probes())) {
    if (x.equation.find("Hess V(theta)||_2 <= L") == std::string::npos ||
        x.witness.find("; iterate t = ") == std::string::npos)
      continue;
    ++rows;
    EXPECT_GT(x.lhs, 0.0) << x.witness;
    if (x.witness.find("; iterate t = 0 ") != std::string::npos) {
      EXPECT_EQ(x.lhs, at0) << x.witness;
    }
  }
  EXPECT_GT(rows, 1);
}

TEST(AssumptionChecks, Lemma1iNegativeControl) {
  const auto& r = run();
  const auto c = paper_constants(r);
  // The worst observed ||Hess V_j|| with a constant just below it must fail.
  const auto res = check_lemma_1_i(r, c.L, probes());
  const double worst = summarize(only(res, "max_j")).worst.lhs;
  EXPECT_GT(summarize(only(check_lemma_1_i(r, 0.9 * worst, probes()), "max_j")).violations, 0);
  // And a horizon-1 constant L' = R (M + G) (H = 1, no 1/(1-gamma)).
  const double L1 = c.R * (c.M + c.G);
  const auto s = summarize(only(check_lemma_1_i(r, L1, probes()), "max_j"));
  std::cout << "lemma 1 (i): worst ||Hess V_j|| = " << worst << ", L = " << c.L << ", L(H=1) = " << L1
            << ", violations with L(H=1): " << s.violations << "\n";
}

// ---------------------------------------------------------------- lemma 1 (ii)
TEST(AssumptionChecks, Lemma1iiPerTrajectoryBounds) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_lemma_1_ii(r, c.L_g, c.C_g, probes());
  const auto d = sum(res, "L_g");
  const auto n = sum(res, "<= C_g");
  EXPECT_EQ(d.violations + n.violations, 0);
  EXPECT_GT(d.evaluated, 50);
  // The enumeration visits every trajectory of positive probability: sum p = 1.
  const tabular::SoftmaxPolicy<double> p(r.models.parametrization, r.theta0);
  double total = 0;
  tabular::for_each_trajectory(r.models.mdps[0], p, [&](const tabular::TrajectoryVisit& v) { total += v.probability; });
  EXPECT_NEAR(total, 1.0, 1e-12);
}

// The pair (theta_0^t, theta_{n-1}^t) of two agents' copies is evaluated only where they differ:
// at t = 0 every copy is theta^0 (nonzero here), so there is no such pair (mutation a735faf9, a
// difference turned into a sum, survived without it and added zero-distance pairs).
TEST(AssumptionChecks, Lemma1iiCrossAgentPairsOnlyWhereTheCopiesDiffer) {
  const auto& r = run();
  ASSERT_GT(Eigen::Map<const Eigen::VectorXd>(r.theta0.data(), static_cast<Eigen::Index>(r.theta0.size())).norm(), 0);
  const auto c = paper_constants(r);
  int at0 = 0, later = 0;
  for (const auto& x : check_lemma_1_ii(r, c.L_g, c.C_g, probes())) {
    at0 += x.witness.find("pair (theta_0^0, theta_4^0)") != std::string::npos;
    later += x.witness.find("pair (theta_0^1, theta_4^1)") != std::string::npos;
  }
  EXPECT_EQ(at0, 0);
  EXPECT_GT(later, 0);  // after one mixing the copies differ
}

TEST(AssumptionChecks, Lemma1iiNegativeControls) {
  const auto& r = run();
  const auto c = paper_constants(r);
  // C_g with a too small horizon (H' = 1: sqrt(G) R) and L_g / 10.
  const auto res = check_lemma_1_ii(r, c.L_g / 10, std::sqrt(c.G) * c.R, probes());
  EXPECT_GT(summarize(only(res, "<= C_g")).violations, 0);
  EXPECT_GT(summarize(only(res, "L_g")).violations, 0);
  // Too many trajectories: not applicable, never silently skipped.
  const auto na = check_lemma_1_ii(r, c.L_g, c.C_g, probes(), 100);
  ASSERT_EQ(na.size(), 1u);
  EXPECT_EQ(na[0].verdict, Verdict::NotApplicable);
}

// ---------------------------------------------------------------- lemma 2
TEST(AssumptionChecks, Lemma2LocalBoundHoldsEqualityIsNot) {
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_lemma_2(r, c, probes());
  EXPECT_EQ(sum(res, "W_seg").violations, 0);
  sum(res, "C_omega^2 with W_omega_path");
  for (const auto& x : res) EXPECT_EQ(x.label, "lemma 2");  // the inequalities only
  // The printed '=' is one finding, not one failure per pair.
  const auto pairs = lemma_2_pairs(r, probes(), {0.01, 0.1, 1.0, 3.0});
  const auto eq = lemma_2_printed_equality(pairs, *r.models.parametrization, c.C_omega2, r.description);
  EXPECT_EQ(eq.label, "lemma 2: printed '='");
  EXPECT_EQ(eq.verdict, Verdict::Fails);
  const std::string all = "fails at " + std::to_string(pairs.size()) + " of " + std::to_string(pairs.size());
  EXPECT_NE(eq.witness.find(all), std::string::npos) << eq.witness;  // "=" is an identity nowhere
  std::cout << "lemma 2: worst Var / (C_omega^2 ||Delta||^2) = " << eq.ratio << "\n";
  EXPECT_LT(eq.ratio, 1.0);  // Var is below C_omega^2 ||Delta||^2: '<=' is what holds
}

TEST(AssumptionChecks, Lemma2PrintedEqualityNegativeControlHoldsWhereDeltaIsZero) {
  // At theta~ = theta both sides are 0: the literal '=' holds, so the finding is earned by the
  // pairs where Var != C_omega^2 ||Delta||^2, not by the check.
  const auto& r = run();
  const auto c = paper_constants(r);
  auto pairs = lemma_2_pairs(r, probes(), {0.01});
  for (auto& q : pairs) q.theta_tilde = q.theta;
  const auto eq = lemma_2_printed_equality(pairs, *r.models.parametrization, c.C_omega2, r.description);
  EXPECT_EQ(eq.verdict, Verdict::Holds) << eq.witness;
  EXPECT_NE(eq.witness.find("fails at 0 of"), std::string::npos) << eq.witness;
  EXPECT_EQ(lemma_2_printed_equality({}, *r.models.parametrization, c.C_omega2, "none").verdict,
            Verdict::NotApplicable);
}

// The constant of the W_seg form, by hand: H (2 H G + M) = 4 (2 * 4 * 2 + 1/2) = 66 for the tiny
// models (H = 4, G = 2, M = 1/2); with W_seg = 0 the bound is 66 ||Delta||^2 (mutation a0139d4f,
// + M to - M, survived without it: the bound holds either way).
TEST(AssumptionChecks, Lemma2ConstantIsTheHandDerivedOne) {
  const auto& r = run();
  const auto c = paper_constants(r);
  ASSERT_EQ(c.H, 4);
  ASSERT_EQ(c.G, 2.0);
  ASSERT_EQ(c.M, 0.5);
  int rows = 0;
  for (const auto& x : check_lemma_2(r, c, probes(), {0.5}, 8, 0.0)) {
    if (x.equation.find("W_seg") == std::string::npos) continue;
    ++rows;
    const auto at = x.witness.find("||Delta||^2 = ");
    ASSERT_NE(at, std::string::npos) << x.witness;
    const double d2 = std::stod(x.witness.substr(at + 14));
    EXPECT_NEAR(x.rhs, 66.0 * d2, 1e-12 * 66.0 * d2) << x.witness;
  }
  EXPECT_GT(rows, 0);
}

TEST(AssumptionChecks, Lemma2NegativeControl) {
  // Without the (1 + W_seg) factor the bound H(2HG+M)||Delta||^2 grows quadratically while Var
  // grows exponentially: far pairs violate it.
  const auto& r = run();
  const auto c = paper_constants(r);
  const auto res = check_lemma_2(r, c, probes(), {20.0, 40.0}, 8, 0.0);
  EXPECT_GT(summarize(only(res, "W_seg")).violations, 0);
  // With the grid max the same pairs satisfy it.
  EXPECT_EQ(summarize(only(check_lemma_2(r, c, probes(), {20.0, 40.0}, 8), "W_seg")).violations, 0);
}

// The suites' own runs meet Assumption 2.1 (W doubly stochastic, nonnegative, on the graph's
// support), so every check on them is inside the paper's assumptions on W: quick and default (the
// coop-nav complete graph exists only in default; mutation c4bc5ba9, a weight of it 0.5 to 0.25,
// survived the quick suite's tests without this).
TEST(AssumptionChecks, EverySuiteRunsMixingMatrixMeetsAssumption6) {
  for (const char* suite : {"quick", "default"}) {
    const auto ctx = make_suite(suite, 0);
    int runs = 0;
    auto all = ctx.runs;
    for (const auto& e : ctx.ensembles) all.insert(all.end(), e.runs.begin(), e.runs.end());
    for (const auto& r : all) {
      ++runs;
      const auto s = summarize(check_assumption_6(r.W, r.description));
      EXPECT_EQ(s.violations, 0) << suite << ": " << s.worst.witness;
    }
    EXPECT_GT(runs, 3) << suite;
  }
}

// ---------------------------------------------------------------- the registry
TEST(AssumptionChecks, GroupIsRegisteredInOrder) {
  const auto g = assumption_statements();
  const std::vector<std::string> labels{"assumption 6", "assumption 0",        "assumption 1", "assumption 5",
                                        "assumption 3", "assumption 4",        "lemma 1 (i)",  "lemma 1 (ii)",
                                        "lemma 2",      "lemma 2: printed '='"};
  ASSERT_EQ(g.size(), labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    EXPECT_EQ(g[k].label, labels[k]);
    EXPECT_NE(find_statement(labels[k]), nullptr);
  }
}

}  // namespace
}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {
namespace {
// The per-equation breakdown of the group on the default suite (for proofs_checks/README.md; slow,
// disabled: run with --gtest_also_run_disabled_tests --gtest_filter='*DefaultSuiteBreakdown').
TEST(AssumptionChecks, DISABLED_DefaultSuiteBreakdown) {
  const auto ctx = make_suite("default", 0);
  for (const auto& r : ctx.runs) {
    std::cout << r.description.substr(0, 40) << ": V(thetabar^t) =";
    for (const auto& rec : r.records) std::cout << " " << rec.value_at_mean;
    const auto b = delta_bracket(r);
    bool shared = true;
    for (const auto& m : r.models.mdps) shared = shared && m.dynamics() == r.models.mdps[0].dynamics();
    std::cout << "\n  bracket [" << b.v_star_lower << " (" << b.lower_source << "), " << b.v_star_upper << " ("
              << b.upper_source << ")], shared dynamics: " << shared;
    if (shared) {
      std::vector<double> avg(r.models.mdps[0].entry_rewards().size(), 0.0);
      for (const auto& m : r.models.mdps)
        for (std::size_t k = 0; k < avg.size(); ++k)
          avg[k] += m.entry_rewards()[k] / static_cast<double>(r.models.mdps.size());
      std::cout << ", averaged-reward DP optimum " << nonstationary_optimum(r.models.mdps[0].with_rewards(avg, "avg"));
      for (const auto& m : r.models.mdps) std::cout << ", V_i^* " << nonstationary_optimum(m);
    }
    std::cout << "\n";
  }
  for (const auto& st : assumption_statements()) {
    const auto res = st.run(ctx);
    std::vector<std::string> eqs;
    for (const auto& r : res)
      if (std::find(eqs.begin(), eqs.end(), r.equation) == eqs.end()) eqs.push_back(r.equation);
    for (const auto& e : eqs) {
      std::vector<CheckResult> sel;
      for (const auto& r : res)
        if (r.equation == e) sel.push_back(r);
      const auto s = summarize(sel);
      double max_ratio = -INFINITY;
      const CheckResult* worst = nullptr;
      for (const auto& r : sel)
        if (r.verdict != Verdict::NotApplicable && r.ratio > max_ratio) {
          max_ratio = r.ratio;
          worst = &r;
        }
      std::cout << "| " << st.label << " | " << e << " | " << s.evaluated << " | " << s.violations << " | "
                << to_string(s.verdict) << " | " << max_ratio << " | " << (worst ? worst->lhs : NAN) << " | "
                << (worst ? worst->rhs : NAN) << " | " << (worst ? worst->witness.substr(0, 260) : "") << " |\n";
    }
  }
}
}  // namespace
}  // namespace mdnpg::proofs_checks
