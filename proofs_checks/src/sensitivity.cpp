// The sensitivity of a statement's verdict to a scale on its bound (checks.hpp bound_sensitivity).
#include <cmath>

#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {

std::optional<bool> holds_with_bound_scaled(const CheckResult& r, double f) {
  if (r.verdict == Verdict::NotApplicable || r.verdict == Verdict::Inconclusive ||
      r.kind == CheckKind::MonteCarloInequality)
    return std::nullopt;
  if (r.kind == CheckKind::Identity) return identity_holds(r.lhs, r.rhs, f * r.tolerance);
  return le_holds(r.lhs, f * r.rhs, r.tolerance);
}

bool BoundSensitivity::holds_at(double f) const {
  for (const auto& r : scaled)
    if (!*holds_with_bound_scaled(r, f)) return false;
  return true;
}

BoundSensitivity bound_sensitivity(const std::vector<CheckResult>& results) {
  BoundSensitivity s;
  for (const auto& r : results) {
    const auto at_one = holds_with_bound_scaled(r, 1.0);
    if (!at_one) {
      if (r.verdict != Verdict::NotApplicable) ++s.skipped;
      continue;
    }
    if (*at_one != (r.verdict != Verdict::Fails)) {  // a custom rule decided this verdict
      ++s.skipped;
      continue;
    }
    s.scaled.push_back(r);
  }
  s.evaluations = static_cast<int>(s.scaled.size());
  if (s.scaled.empty()) return s;
  s.holds_at_one = s.holds_at(1.0);
  // The far end of the search: below 1 for a statement that holds, above 1 for one that fails.
  const double end = s.holds_at_one ? kSensitivityMin : kSensitivityMax;
  if (s.holds_at(end) == s.holds_at_one) {  // no scale in range flips it
    s.scale = s.holds_at_one ? 0.0 : INFINITY;
    return s;
  }
  // Bisection in log f between 1 (verdict as recorded) and `end` (the other verdict): 80 halvings
  // of a log range of at most 690 leave a relative bracket below 1e-20, under double precision.
  double a = 0.0, b = std::log(end);
  for (int k = 0; k < 80; ++k) {
    const double m = 0.5 * (a + b);
    (s.holds_at(std::exp(m)) == s.holds_at_one ? a : b) = m;
  }
  s.bracket_low = std::exp(std::min(a, b));
  s.bracket_high = std::exp(std::max(a, b));
  s.scale = s.bracket_high;  // in both cases: the smallest scale found at which the statement holds
  return s;
}

}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {
namespace {
/// X + delta max|X| xi, xi a fixed +-1 pattern of the stream `rng` (the same for every delta).
void perturb(Eigen::MatrixXd& X, double delta, Rng& rng) {
  const double scale = X.size() > 0 ? X.cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index k = 0; k < X.size(); ++k) X.data()[k] += delta * scale * (rng.uniform01() < 0.5 ? -1.0 : 1.0);
}

void perturb_run(RunInstance& r, double delta, Rng& rng) {
  for (auto& st : r.states)
    for (auto* X : {&st.theta, &st.v, &st.y, &st.d}) perturb(*X, delta, rng);
  perturb(r.theta_final, delta, rng);
}

bool fails_on(const Statement& s, const SuiteContext& ctx, bool* threw) {
  try {
    return summarize(s.run(ctx)).violations > 0;
  } catch (const std::exception&) {
    *threw = true;
    return true;  // a check that cannot be computed on the corrupted input has noticed it
  }
}
}  // namespace

SuiteContext corrupt_iterates(const SuiteContext& ctx, double delta) {
  SuiteContext c = ctx;
  Rng rng(derive_seed(ctx.seed, kCorruptionStream));
  for (auto& r : c.runs) perturb_run(r, delta, rng);
  for (auto& e : c.ensembles)
    for (auto& r : e.runs) perturb_run(r, delta, rng);
  return c;
}

IterateSensitivity iterate_sensitivity(const Statement& s, const SuiteContext& ctx, int steps) {
  IterateSensitivity out;
  bool threw = false;
  out.fails_uncorrupted = fails_on(s, ctx, &threw);
  auto flips = [&](double delta) {
    return fails_on(s, corrupt_iterates(ctx, delta), &out.threw) != out.fails_uncorrupted;
  };
  if (!flips(kIterateCorruptionMax)) {
    out.delta = INFINITY;  // unchanged up to a corruption of the iterates' own size
    return out;
  }
  if (flips(kIterateCorruptionMin)) {
    out.delta = out.bracket_low = out.bracket_high = kIterateCorruptionMin;
    return out;
  }
  double a = std::log(kIterateCorruptionMin), b = std::log(kIterateCorruptionMax);  // a: same verdict, b: flipped
  for (int k = 0; k < steps; ++k) {
    const double m = 0.5 * (a + b);
    (flips(std::exp(m)) ? b : a) = m;
  }
  out.bracket_low = std::exp(a);
  out.bracket_high = out.delta = std::exp(b);
  return out;
}

}  // namespace mdnpg::proofs_checks
