// RapidCheck property of the ascent group: on random small Garnet models, random doubly
// stochastic W (the ring of tests/support/graphs.hpp, its lazy version, the complete graph J/n,
// a random mixture of permutation matrices), random damping, momentum and seed, and a random
// step eta = (k/8) mu_F/(8L) within the lemma's condition, Lemma `lemma ascent` (every prefix T),
// `tmp 4` and every step of its proof hold on the realised path. The worst ratio lhs/rhs found
// per statement is printed by the test that follows.
// Reproduce a failure with RC_PARAMS="seed=<seed printed by RapidCheck>" build/bin/property_tests.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <functional>
#include <iostream>
#include <map>
#include <numeric>

#include "mdnpg/proofs_checks/ascent_checks.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/random.hpp"
#include "support/graphs.hpp"

namespace mdnpg::proofs_checks {
namespace {

std::map<std::string, double>& ascent_worst() {
  static std::map<std::string, double> w;
  return w;
}

/// A doubly stochastic W of one of four kinds on n agents (kind 0, 1 need n >= 3).
Eigen::MatrixXd random_W(int kind, int n, std::uint64_t seed) {
  if (kind == 0 && n >= 3) return test::ring_W(n);
  if (kind == 1 && n >= 3) return 0.5 * (Eigen::MatrixXd::Identity(n, n) + test::ring_W(n));
  if (kind == 2) return Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  // Birkhoff: a convex combination of the identity and two random permutations.
  Rng rng(seed);
  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(n, n) / 3.0;
  for (int k = 0; k < 2; ++k) {
    std::vector<int> p(static_cast<std::size_t>(n));
    std::iota(p.begin(), p.end(), 0);
    for (int i = n - 1; i > 0; --i)
      std::swap(p[static_cast<std::size_t>(i)], p[rng.uniform_int(static_cast<std::uint64_t>(i + 1))]);
    for (int i = 0; i < n; ++i) W(i, p[static_cast<std::size_t>(i)]) += 1.0 / 3.0;
  }
  return W;
}

RC_GTEST_PROP(AscentProperties, LemmaAndItsStepsHoldWithinTheCondition, ()) {
  const int S = *rc::gen::inRange(2, 5), A = *rc::gen::inRange(2, 4), H = *rc::gen::inRange(2, 5),
            n = *rc::gen::inRange(2, 6);
  const int b = *rc::gen::inRange(1, S + 1), kind = *rc::gen::inRange(0, 4), k = *rc::gen::inRange(1, 9);
  const double eps = *rc::gen::element(0.05, 0.1, 0.5, 1.0), beta = *rc::gen::element(0.1, 0.2, 0.5, 1.0);
  const auto seed = *rc::gen::inRange<std::uint64_t>(0, 1u << 30);
  core::AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(tabular::garnet({.num_states = S,
                                      .num_actions = A,
                                      .branching = b,
                                      .gamma = 0.9,
                                      .horizon = H,
                                      .seed = derive_seed(seed, static_cast<std::uint64_t>(i))}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
  const auto W = random_W(kind, n, derive_seed(seed, 99));
  core::MdnpgOptions o;
  o.iterations = 4;
  o.momentum = beta;
  o.preconditioner.damping = eps;
  o.seed = seed;
  RunInstance shell;
  shell.models = m;
  shell.W = W;
  shell.options = o;
  const auto c0 = paper_constants(shell);
  RC_PRE(c0.L > 0);
  o.step_size = k / 8.0 * c0.mu_F / (8 * c0.L);
  Rng rng(derive_seed(seed, 98));
  std::vector<double> theta0(static_cast<std::size_t>(S * A));
  for (auto& x : theta0) x = rng.uniform(-1.5, 1.5);
  const auto r = make_run_instance(m, W, o, theta0, "property");
  const auto c = paper_constants(r);
  RC_ASSERT(check_ascent_step_size(r, c)[0].verdict == Verdict::Holds);
  using RunCheck = std::function<std::vector<CheckResult>(const RunInstance&, const PaperConstants&)>;
  std::vector<RunCheck> checks = {
      [](const RunInstance& x, const PaperConstants& pc) { return check_lemma_ascent(x, pc); },
      [](const RunInstance& x, const PaperConstants& pc) { return check_tmp4(x, pc); },
      check_tmp1,
      check_tmp2,
      check_h_lower,
      check_h_upper,
      check_d_equals_hy,
      check_eq3_arithmetic};
  for (auto step : {AscentStep::Eq1, AscentStep::Eq2, AscentStep::Eq3, AscentStep::Eq4, AscentStep::Eq5,
                    AscentStep::Eq6Fact, AscentStep::Eq6, AscentStep::Tmp3})
    checks.push_back([step](const RunInstance& x, const PaperConstants& pc) { return check_ascent_step(step, x, pc); });
  for (const auto& f : checks) {
    const auto s = summarize(f(r, c));
    RC_ASSERT(s.evaluated > 0);
    if (s.violations > 0)
      RC_FAIL(s.label + " fails: " + s.worst.witness + " (S=" + std::to_string(S) + ", A=" + std::to_string(A) +
              ", H=" + std::to_string(H) + ", n=" + std::to_string(n) + ", W kind " + std::to_string(kind) + ")");
    RC_ASSERT(s.verdict != Verdict::NotApplicable);
    auto& w = ascent_worst()[s.label];
    w = std::max(w, s.worst_ratio);
  }
  RC_ASSERT(summarize(check_jensen_dbar(r)).violations == 0);
}

TEST(AscentProperties, ReportWorstRatios) {
  for (const auto& [label, w] : ascent_worst())
    std::cout << "[ascent property] " << label << ": worst ratio " << w << "\n";
  SUCCEED();
}

}  // namespace
}  // namespace mdnpg::proofs_checks
