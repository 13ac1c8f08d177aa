// RapidCheck properties of the model group (model_checks.hpp) over random tiny models and
// thetas: every identity the paper states correctly holds within its derived tolerance for every
// instance, and the two findings (the 1/2 of `npg optimization`, the 1/(1-gamma) of
// `eq discounted FIM`) appear on every instance with a non-degenerate Fisher. The worst
// |lhs - rhs| / tolerance seen is printed by the last test.
// Reproduce a failure with RC_PARAMS="seed=<seed printed by RapidCheck>" build/bin/property_tests.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/model_checks.hpp"
#include "support/graphs.hpp"
#include "support/models.hpp"

namespace mdnpg::proofs_checks {
namespace {

std::map<std::string, double>& model_worst() {
  static std::map<std::string, double> w;
  return w;
}

/// Asserts no violation and records the worst |lhs - rhs| / tolerance per label.
void assert_holds(const std::vector<CheckResult>& res) {
  for (const auto& r : res) {
    if (r.verdict == Verdict::Fails)
      RC_FAIL(r.label + ": " + r.equation + " lhs " + std::to_string(r.lhs) + " rhs " + std::to_string(r.rhs) +
              " tol " + std::to_string(r.tolerance) + " at " + r.witness);
    if (r.verdict == Verdict::NotApplicable) continue;
    auto& w = model_worst()[r.label];
    w = std::max(w, r.tolerance > 0 ? std::abs(r.lhs - r.rhs) / r.tolerance : 0.0);
  }
}

struct Instance {
  std::uint64_t seed;
  int S, A, H, gamma_index;
  double step, baseline;
};

rc::Gen<Instance> instance() {
  return rc::gen::build<Instance>(
      rc::gen::set(&Instance::seed, rc::gen::arbitrary<std::uint64_t>()),
      rc::gen::set(&Instance::S, rc::gen::inRange(1, 4)), rc::gen::set(&Instance::A, rc::gen::inRange(2, 4)),
      rc::gen::set(&Instance::H, rc::gen::inRange(1, 5)), rc::gen::set(&Instance::gamma_index, rc::gen::inRange(0, 3)),
      rc::gen::set(&Instance::step, rc::gen::map(rc::gen::inRange(1, 9), [](int k) { return k / 4.0; })),
      rc::gen::set(&Instance::baseline, rc::gen::map(rc::gen::inRange(-8, 9), [](int k) { return k / 2.0; })));
}

ModelPoint point(const Instance& c) {
  const double gammas[3] = {0.0, 0.5, 0.9};
  auto mdp = test::random_tiny_mdp(c.seed, {.S = c.S, .A = c.A, .H = c.H, .gamma = gammas[c.gamma_index]});
  return {mdp, tabular::SoftmaxParametrization::tabular(c.S, c.A),
          test::random_theta(c.seed, static_cast<std::size_t>(c.S * c.A), 2.0),
          "rc(seed=" + std::to_string(c.seed) + ")"};
}

RC_GTEST_PROP(ModelProperties, Grad2AndImportanceSamplingHold, ()) {
  const Instance c = *instance();
  const auto p = point(c);
  assert_holds(check_grad2({p}, {0.0, c.baseline}, reinforce_estimator(), "eq: grad2"));
  auto nw = p.theta;
  for (std::size_t k = 0; k < nw.size(); ++k) nw[k] += c.step * (k % 2 == 0 ? 1.0 : -0.5);
  assert_holds(check_important_sampling({{p.mdp, p.param, p.theta, nw, p.where}}, c.baseline, paper_log_weight()));
}

RC_GTEST_PROP(ModelProperties, FisherIdentitiesHold, ()) {
  const Instance c = *instance();
  const auto p = point(c);
  assert_holds(check_fim_2({p}, false));
  assert_holds(check_npg_range({p}, nullptr));
  assert_holds(check_fim_limit({p}, nullptr));  // NotApplicable for periodic / reducible chains
  if (c.gamma_index > 0) {
    assert_holds(check_discounted_fim({p}, true));
    // the paper's factor fails exactly when the discounted Fisher is not zero
    const auto paper = check_discounted_fim({p}, false);
    if (discounted_fisher()(p.mdp, p.policy()).cwiseAbs().maxCoeff() > 1e-6)
      RC_ASSERT(paper[0].verdict == Verdict::Fails);
  }
}

RC_GTEST_PROP(ModelProperties, NpgQuadraticHasTheOneHalf, ()) {
  const Instance c = *instance();
  const auto p = point(c);
  const auto res = check_npg_optimization({p}, trajectory_fisher(), c.seed);
  // res[0]: the paper's quadratic, res[1]: with 1/2 (the Taylor term). The paper's form is never
  // supported, the Taylor form never refuted. Where the Taylor row is decisive (its error bar below
  // half-way to 2), it holds within its derived tolerance, the paper's ratio is 1/2 within half that
  // tolerance, and the paper's row fails or is itself Inconclusive (its rounding term is not halved).
  RC_CLASSIFY(res[1].verdict == Verdict::Inconclusive, "inconclusive point");
  RC_ASSERT(res[0].verdict == Verdict::Fails || res[0].verdict == Verdict::Inconclusive);
  RC_ASSERT(res[1].verdict != Verdict::Fails);
  if (res[1].verdict == Verdict::Inconclusive) {
    RC_ASSERT(res[1].tolerance >= 0.5);
    return;
  }
  assert_holds({res[1]});
  RC_ASSERT(std::abs(res[0].lhs - 0.5) <= 0.5 * res[1].tolerance + 1e-12);
}

RC_GTEST_PROP(ModelProperties, ProductPolicyFisherIsBlockDiagonal, ()) {
  const Instance c = *instance();
  const int A1 = c.A, A2 = 2;
  auto mdp = test::random_tiny_mdp(c.seed, {.S = c.S, .A = A1 * A2, .H = c.H});
  const auto param = tabular::SoftmaxParametrization::product(c.S, {A1, A2});
  const ModelPoint p{mdp, param, test::random_theta(c.seed, static_cast<std::size_t>(param->num_params()), 2.0),
                     "rc product"};
  assert_holds(check_lemma_fim(p, param->agent_blocks(), param->action_sizes()));
}

RC_GTEST_PROP(ModelProperties, GradientTrackingTracksTheAverage, ()) {
  const Instance c = *instance();
  const int n = 2 + static_cast<int>(c.seed % 3);
  core::AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(test::random_tiny_mdp(c.seed + static_cast<std::uint64_t>(i), {.S = c.S, .A = c.A, .H = c.H}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(c.S, c.A);
  assert_holds(check_gt(gradient_tracking_run(m, test::ring_W(n), c.step, 6, "rc ring")));
}

TEST(ModelProperties, ZReportWorstRatios) {
  for (const auto& [label, w] : model_worst())
    std::cout << "  worst |lhs - rhs| / tolerance for " << label << ": " << w << "\n";
  SUCCEED();
}

}  // namespace
}  // namespace mdnpg::proofs_checks
