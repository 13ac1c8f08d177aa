// The model group (model_checks.hpp) on fixed instances: each statement's verdict, and a
// negative control (a corrupted estimator, a swapped ratio, a wrong Fisher, a non-product policy,
// a row-stochastic-only W) that must make the check fail.
#include <gtest/gtest.h>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/random.hpp"
#include "support/graphs.hpp"

namespace mdnpg::proofs_checks {
namespace {

constexpr std::uint64_t kSeed = 11;

CheckSummary summary_of(const std::vector<CheckResult>& res, const std::string& equation_prefix) {
  std::vector<CheckResult> sel;
  for (const auto& r : res)
    if (r.equation.rfind(equation_prefix, 0) == 0) sel.push_back(r);
  return summarize(sel);
}

TEST(ModelChecksTest, Grad2HoldsByFourRoutes) {
  const auto pts = tiny_points(kSeed, 3);
  const auto res = check_grad2(pts, {0.0, -2.0, 10.0}, reinforce_estimator(), "eq: grad2");
  const auto s = summarize(res);
  EXPECT_EQ(s.violations, 0) << s.worst.equation << " " << s.worst.witness << " lhs " << s.worst.lhs << " tol "
                             << s.worst.tolerance;
  // every route was evaluated: FD per point, DP and enumeration per baseline
  EXPECT_EQ(summary_of(res, "grad V (B4) = central").evaluated, 3);
  EXPECT_EQ(summary_of(res, "E[g] (moment DP").evaluated, 9);
  EXPECT_EQ(summary_of(res, "E[g] (enumeration").evaluated, 9);
}

TEST(ModelChecksTest, Grad2FailsForCorruptedEstimators) {
  const auto pts = tiny_points(kSeed, 2);
  // The return without gamma^h (gamma = 0.9 on these models).
  const GradientEstimator undiscounted = [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& p,
                                            double, double b) { return core::reinforce_gradient(tau, p, 1.0, b); };
  // The score with the wrong sign.
  const GradientEstimator flipped = [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& p, double g,
                                       double b) {
    auto v = core::reinforce_gradient(tau, p, g, b);
    for (auto& x : v) x = -x;
    return v;
  };
  for (const auto& est : {undiscounted, flipped}) {
    const auto s = summary_of(check_grad2(pts, {0.0, 0.5}, est, "eq: grad2"), "E[g] (enumeration");
    EXPECT_EQ(s.violations, s.evaluated);
    EXPECT_GT(s.evaluated, 0);
  }
}

TEST(ModelChecksTest, ImportantSamplingHoldsAndTheUnweightedEstimatorIsBiased) {
  for (double step : {0.2, 2.0}) {
    const auto res = check_important_sampling(tiny_pairs(kSeed, 3, step), 0.5, paper_log_weight());
    const auto s = summarize(res);
    EXPECT_EQ(s.violations, 0) << s.worst.equation << " " << s.worst.witness;
    const auto bias = summary_of(res, "||E_new[g(.|theta_old)]");
    EXPECT_EQ(bias.evaluated, 3);
    EXPECT_EQ(bias.violations, 0);
    EXPECT_GT(bias.worst.rhs, 1e3 * bias.worst.lhs);  // the bias is far from rounding level
  }
}

TEST(ModelChecksTest, ImportantSamplingDynamicProgrammeRouteSeparatesWeightedAndUnweighted) {
  // A Garnet too big to enumerate (S=6, A=3, H=8): the moment-DP route.
  const auto mdp =
      tabular::garnet({.num_states = 6, .num_actions = 3, .branching = 3, .gamma = 0.9, .horizon = 8, .seed = 5});
  ASSERT_GT(tabular::trajectory_count_bound(mdp), 200'000);
  const auto param = tabular::SoftmaxParametrization::tabular(6, 3);
  std::vector<double> a(18), b(18);
  for (std::size_t k = 0; k < 18; ++k) {
    a[k] = 0.1 * static_cast<double>(k % 5);
    b[k] = a[k] + (k % 2 ? 0.3 : -0.2);
  }
  const auto res = check_important_sampling({{mdp, param, a, b, "garnet(6,3,3,H=8)"}}, 0.5, paper_log_weight());
  const auto s = summarize(res);
  EXPECT_EQ(s.evaluated, 4);
  EXPECT_EQ(s.violations, 0) << s.worst.equation << " " << s.worst.witness;
  EXPECT_GT(summary_of(res, "||E_new[g(.|theta_old)]").worst.rhs, 1e-3);  // the unweighted DP mean is biased
}

TEST(ModelChecksTest, ImportantSamplingFailsWithTheSwappedRatio) {
  const auto res = check_important_sampling(tiny_pairs(kSeed, 3, 0.5), 0.5, swapped_log_weight());
  EXPECT_EQ(summary_of(res, "E_new[omega] = 1").violations, 3);
  EXPECT_EQ(summary_of(res, "E_new[omega g").violations, 3);
  EXPECT_EQ(summary_of(res, "Var(omega)").violations, 3);
}

TEST(ModelChecksTest, ImportantSamplingIsNotApplicableWithoutAStep) {
  const auto res = check_important_sampling(tiny_pairs(kSeed, 1, 0.0), 0.0, paper_log_weight());
  EXPECT_EQ(summary_of(res, "||E_new[g(.|theta_old)]").worst.verdict, Verdict::NotApplicable);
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
  const auto paper = summary_of(res, "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((s u)");
  const auto taylor = summary_of(res, "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((1/2)");
  EXPECT_EQ(paper.evaluated, 3);
  EXPECT_EQ(paper.violations, 3);  // the finding: KL ~ (1/2) delta^T F delta, not delta^T F delta
  EXPECT_NEAR(paper.worst.lhs, 0.5, 1e-5);
  EXPECT_EQ(taylor.violations, 0) << taylor.worst.witness;
  // negative control: the discounted Fisher in place of the trajectory one
  const auto wrong = summary_of(check_npg_optimization(tiny_points(kSeed, 3), discounted_fisher(), kSeed),
                                "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((1/2)");
  EXPECT_EQ(wrong.violations, 3);
}

// A near-deterministic policy (theta scaled by 60: u^T F u ~ 1e-25) puts KL at the rounding level of
// its terms at every base step: the limit's error bar reaches half-way to the other constant, so
// neither form is supported nor refuted (Inconclusive, not "holds"). The same point at scale 1 is
// decisive (the control of the control).
TEST(ModelChecksTest, NpgOptimizationIsInconclusiveWhereKlIsAtRoundingLevel) {
  auto pts = tiny_points(kSeed, 1);
  const auto decisive = check_npg_optimization(pts, trajectory_fisher(), kSeed);
  ASSERT_EQ(decisive.size(), 2u);
  EXPECT_EQ(decisive[0].verdict, Verdict::Fails);
  EXPECT_NE(decisive[1].verdict, Verdict::Inconclusive);
  for (auto& x : pts[0].theta) x *= 60;
  const auto res = check_npg_optimization(pts, trajectory_fisher(), kSeed);
  ASSERT_EQ(res.size(), 2u);
  for (const auto& r : res) {
    EXPECT_EQ(r.verdict, Verdict::Inconclusive) << r.witness << " tol " << r.tolerance;
    EXPECT_NE(r.witness.find("cannot tell the two quadratics apart"), std::string::npos) << r.witness;
  }
  EXPECT_GE(res[0].tolerance, 0.25);
  // The thresholds by hand: half the distance from 1 to the other constant's ratio, |1 - 1/2|/2 for
  // the paper's quadratic and |1 - 2|/2 for the Taylor one (mutation abfc09f3, 1 - x to 1 + x,
  // survived without these: its 0.75 and 1.5 are also exceeded at this point).
  EXPECT_NE(res[0].witness.find(" >= 0.25 (half-way"), std::string::npos) << res[0].witness;
  EXPECT_NE(res[1].witness.find(" >= 0.5 (half-way"), std::string::npos) << res[1].witness;
  EXPECT_EQ(summarize(res).verdict, Verdict::Inconclusive);
}

TEST(ModelChecksTest, Opti1PgStepMinimizesTheProximalProblem) {
  const auto pts = tiny_points(kSeed, 3);
  const auto ok = summarize(check_opti_1(pts, paper_pg_update(), kSeed));
  EXPECT_EQ(ok.evaluated, 3 * 3 * 2);  // 3 points x 3 step sizes x (stationarity, minimality)
  EXPECT_EQ(ok.violations, 0) << ok.worst.witness;
  // Negative control: a step twice as long is not the minimizer (stationarity fails: grad f = g).
  const PgMinimizer twice = [](const Eigen::VectorXd& th, const Eigen::VectorXd& g, double eta) -> Eigen::VectorXd {
    return th + 2 * eta * g;
  };
  EXPECT_GT(summarize(check_opti_1(pts, twice, kSeed)).violations, 0);
  // Zero rewards at theta = 0: grad V = 0 and theta* = theta = 0, so the stationarity's scale is 0
  // and its tolerance is the floor 1e-300 alone; the identity 0 = 0 holds there (mutation 36fd5f7d,
  // + 1e-300 to - 1e-300, survived without it: a negative tolerance is refused by check_identity).
  const ModelPoint zero{test::random_tiny_mdp(5, {.S = 3, .A = 2, .H = 3, .reward_scale = 0.0}),
                        tabular::SoftmaxParametrization::tabular(3, 2), std::vector<double>(6, 0.0), "zero rewards"};
  const auto z = check_opti_1({zero}, paper_pg_update(), kSeed);
  EXPECT_EQ(summarize(z).violations, 0) << summarize(z).worst.witness;
  EXPECT_EQ(z.front().lhs, 0.0);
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

tabular::CollaborativeModel tiny_coop_model(int horizon = 2) {
  tabular::CoopNavOptions c;
  c.rows = 1;
  c.cols = 2;
  c.num_agents = 2;
  c.horizon = horizon;
  c.seed = kSeed;
  return tabular::cooperative_navigation(c);
}

ModelPoint tiny_coop_point(const tabular::CollaborativeModel& cm) {
  Rng rng(kSeed);
  std::vector<double> th(static_cast<std::size_t>(cm.parametrization()->num_params()));
  for (auto& x : th) x = rng.normal();
  return {cm.agent(0), cm.parametrization(), th, "tiny coop"};
}

TEST(ModelChecksTest, Fim2CrossTermsVanishButNotWithTheReturnInside) {
  const auto cm = tiny_coop_model();
  auto pts = tiny_points(kSeed, 3);
  pts.push_back(tiny_coop_point(cm));
  const auto ok = summarize(check_fim_2(pts, false));
  EXPECT_EQ(ok.evaluated, 8);  // two identities per point
  EXPECT_EQ(ok.violations, 0) << ok.worst.witness;
  const auto bad = summarize(check_fim_2(pts, true));
  EXPECT_EQ(bad.evaluated, 4);
  EXPECT_EQ(bad.violations, 4);
}

TEST(ModelChecksTest, FimLimitIsTheStationaryFisherAndNotTheInitialOne) {
  const auto pts = tiny_points(kSeed, 3);
  const auto ok = summarize(check_fim_limit(pts, nullptr));
  EXPECT_EQ(ok.evaluated, 3);
  EXPECT_EQ(ok.violations, 0) << ok.worst.witness;
  EXPECT_EQ(ok.worst.verdict, Verdict::Holds);
  // negative control: rho0 in place of d^pi
  const auto rho0 = [](const ModelPoint& p) {
    const auto& r = p.mdp.initial_distribution();
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())));
  };
  EXPECT_EQ(summarize(check_fim_limit(pts, rho0)).violations, 3);
}

TEST(ModelChecksTest, StationaryDistributionIsInvariant) {
  for (const auto& p : tiny_points(kSeed, 2)) {
    const auto pol = p.policy();
    const auto d = stationary_distribution(p.mdp, pol);
    ASSERT_EQ(d.size(), 3);
    // one step of P_pi from d: d_1 of the model started at d
    std::vector<double> next(3, 0.0);
    std::vector<double> pi(2);
    for (int s = 0; s < 3; ++s) {
      pol.probabilities(s, pi.data());
      for (int a = 0; a < 2; ++a)
        for (auto k = p.mdp.row_begin(s, a); k < p.mdp.row_end(s, a); ++k)
          next[static_cast<std::size_t>(p.mdp.next_state(k))] +=
              d(s) * pi[static_cast<std::size_t>(a)] * p.mdp.probability(k);
    }
    for (int s = 0; s < 3; ++s) EXPECT_NEAR(next[static_cast<std::size_t>(s)], d(s), 1e-14);
    EXPECT_NEAR(d.sum(), 1.0, 1e-15);
  }
}

TEST(ModelChecksTest, DiscountedFimAsWrittenIsOffByOneOverOneMinusGamma) {
  const auto pts = tiny_points(kSeed, 3);
  const auto paper = check_discounted_fim(pts, false);
  // Each point gives: F_disc vs d_rho (one route: consistency), F_disc vs the Geo mixture and the
  // Geo mixture vs d_rho (independent routes).
  const auto d_rho = summary_of(paper, "E[sum_h gamma^h psi psi^T] = E_{s~d_rho}");
  EXPECT_EQ(d_rho.evaluated, 6);
  EXPECT_EQ(d_rho.violations, 6);  // the finding, on both routes
  EXPECT_EQ(d_rho.evaluations(Evidence::Consistency), 3);
  EXPECT_EQ(d_rho.evaluations(Evidence::Independent), 3);  // the Geo route: the finding's support
  EXPECT_NE(d_rho.worst.witness.find("= 10.0000000000000"), std::string::npos)
      << d_rho.worst.witness;  // ratio 1/(1-0.9)
  const auto geo = summary_of(paper, "E[sum_h gamma^h psi psi^T] = E_{H~Geo");
  EXPECT_EQ(geo.evaluated, 3);
  EXPECT_EQ(geo.violations, 0) << geo.worst.witness;
  const auto corrected = summarize(check_discounted_fim(pts, true));
  EXPECT_EQ(corrected.violations, 0) << corrected.worst.witness;
  EXPECT_EQ(corrected.evaluations(Evidence::Independent), 3);  // rebuilt on the Geo route
  EXPECT_EQ(corrected.support, Evidence::Independent);
}

TEST(ModelChecksTest, LemmaFimBlockDiagonalForTheProductPolicyOnly) {
  const auto cm = tiny_coop_model();
  const auto p = tiny_coop_point(cm);
  const auto ok = summarize(check_lemma_fim(p, p.param->agent_blocks(), p.param->action_sizes()));
  EXPECT_EQ(ok.evaluated, 2);
  EXPECT_EQ(ok.violations, 0) << ok.worst.witness;
  // negative control: the same per-agent coordinates with an interaction term
  const auto q = coupled_joint_softmax(cm.agent(0), cm.action_sizes(), p.theta, 1.5);
  const auto res = check_lemma_fim(q, p.param->agent_blocks(), cm.action_sizes());
  EXPECT_EQ(summary_of(res, "F_i(theta_i) is block diagonal").violations, 1);
  EXPECT_GT(summary_of(res, "F_i(theta_i) is block diagonal").worst.lhs, 1e-3);
  EXPECT_EQ(summary_of(res, "diagonal blocks").violations, 0);  // the marginal formula still holds
  // with c = 0 the coupled softmax is the product policy again
  const auto q0 = coupled_joint_softmax(cm.agent(0), cm.action_sizes(), p.theta, 0.0);
  EXPECT_EQ(summarize(check_lemma_fim(q0, p.param->agent_blocks(), cm.action_sizes())).violations, 0);
}

// The proof of Lemma lemma: FIM step by step. On the product policy every printed step holds
// except the exchange of derivative and integral (line 8 to line 9), which fails pointwise at
// H = 2 (p(tau^{-h}) depends on theta through the other steps) and holds at H = 1; the chain's
// conclusion (off-diagonal blocks = 0) holds. A coupled (non-product) joint softmax breaks the
// product, score and derivative steps and the chain, each a negative control.
TEST(ModelChecksTest, LemmaFimProofStepsOneDoesNotFollowAtTwoStepsAndTheCoupledSoftmaxBreaksTheRest) {
  const auto cm = tiny_coop_model();
  const auto p = tiny_coop_point(cm);
  const auto steps = check_lemma_fim_steps(p, p.param->agent_blocks(), p.param->action_sizes());
  const auto labels = lemma_fim_step_labels();
  ASSERT_EQ(steps.size(), labels.size() + 2);  // the chain also per h: line 8's integral, h = 0, 1
  auto any_fails = [](const std::vector<CheckResult>& rs, const std::string& l) {
    bool found = false, fails = false;
    for (const auto& r : rs)
      if (r.label == l) {
        found = true;
        fails = fails || r.verdict == Verdict::Fails;
      }
    EXPECT_TRUE(found) << "no result " << l;
    return fails;
  };
  for (const auto& r : steps) {
    if (r.label == "lemma: FIM: step exchange") {
      EXPECT_EQ(r.verdict, Verdict::Fails) << r.witness;
      // The gap is O(p(tau)), not rounding: p(tau) (S_u S_w - psi_u(h) psi_w(h)) against a tolerance of u p.
      EXPECT_GT(std::abs(r.lhs - r.rhs), 1e6 * r.tolerance) << r.witness;
      EXPECT_NE(r.witness.find("relative gap"), std::string::npos) << r.witness;
    } else {
      EXPECT_NE(r.verdict, Verdict::Fails) << r.label << ": " << r.equation << ": " << r.witness;
    }
    const bool structural = r.label == "lemma: FIM: step factor" || r.label == "lemma: FIM: step linearity";
    EXPECT_EQ(r.evidence, structural ? Evidence::Structural : Evidence::Independent) << r.label;
  }
  // At H = 1 there is no other step for p(tau^{-h}) to depend on: the exchange holds.
  const auto cm1 = tiny_coop_model(1);
  const ModelPoint p1{cm1.agent(0), cm1.parametrization(), p.theta, "tiny coop, H = 1"};
  const auto one = check_lemma_fim_steps(p1, p1.param->agent_blocks(), p1.param->action_sizes());
  EXPECT_EQ(summarize(one).violations, 0) << summarize(one).worst.witness;
  // Negative control: the coupled softmax (c = 1.5) is not a product of the agents' softmaxes.
  const auto q = coupled_joint_softmax(cm.agent(0), cm.action_sizes(), p.theta, 1.5);
  const auto bad = check_lemma_fim_steps(q, p.param->agent_blocks(), cm.action_sizes());
  for (const char* l : {"lemma: FIM: step product", "lemma: FIM: step score", "lemma: FIM: step derivative",
                        "lemma: FIM: step blocks", "lemma: FIM: chain"})
    EXPECT_TRUE(any_fails(bad, l)) << l;
  EXPECT_FALSE(any_fails(bad, "lemma: FIM: step factor"));  // true for every policy
}

TEST(ModelChecksTest, LemmaFimOnTheFactoredPaperSizeModel) {
  // n = 5 agents on a 3x3 grid (the `lemma: FIM` evaluations of the suite): every pair chain's
  // product policy is block diagonal, and the factored Fisher equals the pair chains' folded
  // diagonal blocks. 10 pairs x 2 + 1 evaluations.
  tabular::CoopNavOptions c;
  c.rows = c.cols = 3;
  c.num_agents = 5;
  c.horizon = 8;
  c.start_uniform = true;
  c.collision = tabular::Collision::PerPair;
  const auto f = tabular::cooperative_navigation_factored(c);
  Rng rng(31);
  std::vector<double> th(static_cast<std::size_t>(f.parametrization()->num_params()));
  for (auto& x : th) x = rng.normal();
  const auto res = check_lemma_fim_factored(f, f, th, "test");
  const auto all = summarize(res);
  EXPECT_EQ(all.evaluated, 21);
  EXPECT_EQ(all.violations, 0) << all.worst.witness;
  // Negative control: pair chains of another slip have other marginal occupancies, so the folded
  // diagonal blocks leave the factored ones (the block-diagonal evaluations still hold).
  auto other = c;
  other.slip = 0.3;
  const auto g = tabular::cooperative_navigation_factored(other);
  const auto bad = check_lemma_fim_factored(f, g, th, "test");
  EXPECT_EQ(summary_of(bad, "factored F = blockdiag_j F_j").violations, 1);
  EXPECT_GT(summary_of(bad, "factored F = blockdiag_j F_j").worst.lhs, 1e-4);
  EXPECT_EQ(summary_of(bad, "F_i(theta_i) is block diagonal").violations, 0);
}

TEST(ModelChecksTest, GradientTrackingAverageConsensusNeedsColumnStochasticW) {
  core::AgentModels m;
  for (const auto& p : tiny_points(kSeed, 3)) m.mdps.push_back(p.mdp);
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  const auto ok = summarize(check_gt(gradient_tracking_run(m, test::ring_W(3), 0.5, 10, "tiny ring")));
  EXPECT_EQ(ok.evaluated, 11);
  EXPECT_EQ(ok.violations, 0) << ok.worst.witness;
  Eigen::MatrixXd Wrow(3, 3);  // row sums 1, column sums 1.3, 0.9, 0.8
  Wrow << 0.6, 0.2, 0.2, 0.3, 0.4, 0.3, 0.4, 0.3, 0.3;
  const auto bad = summarize(check_gt(gradient_tracking_run(m, Wrow, 0.5, 10, "row-stochastic W")));
  EXPECT_GT(bad.violations, 9);
}

}  // namespace
}  // namespace mdnpg::proofs_checks
