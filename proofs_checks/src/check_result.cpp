#include "mdnpg/proofs_checks/check_result.hpp"

#include <cmath>
#include <stdexcept>
#include <boost/math/distributions/students_t.hpp>
#include <limits>
#include <numeric>

namespace mdnpg::proofs_checks {

const char* to_string(CheckKind k) {
  switch (k) {
    case CheckKind::Identity: return "identity";
    case CheckKind::PathwiseInequality: return "pathwise inequality";
    case CheckKind::ConditionalInequality: return "conditional-expectation inequality";
    case CheckKind::MonteCarloInequality: return "Monte Carlo inequality";
    case CheckKind::Arithmetic: return "arithmetic";
  }
  return "?";
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Holds: return "holds";
    case Verdict::Tight: return "tight";
    case Verdict::Vacuous: return "vacuous";
    case Verdict::Fails: return "fails";
    case Verdict::NotApplicable: return "not applicable";
    case Verdict::Inconclusive: return "inconclusive";
  }
  return "?";
}

const char* to_string(Evidence e) {
  switch (e) {
    case Evidence::Independent: return "independent";
    case Evidence::Consistency: return "consistency";
    case Evidence::Structural: return "structural";
    case Evidence::Condition: return "condition";
  }
  return "?";
}

CheckResult as_consistency(CheckResult r, std::string route) {
  r.evidence = Evidence::Consistency;
  r.evidence_note = std::move(route);
  return r;
}

CheckResult as_structural(CheckResult r, std::string why) {
  r.evidence = Evidence::Structural;
  r.evidence_note = std::move(why);
  return r;
}

std::vector<CheckResult> with_evidence(std::vector<CheckResult> rs, Evidence e, const std::string& note) {
  for (auto& r : rs) {
    r.evidence = e;
    r.evidence_note = note;
  }
  return rs;
}

namespace {
double safe_ratio(double lhs, double rhs) {
  if (rhs == 0.0) return lhs == 0.0 ? 1.0 : std::numeric_limits<double>::infinity() * (lhs > 0 ? 1 : -1);
  return lhs / rhs;
}
}  // namespace

CheckResult check_identity(std::string label, std::string equation, double lhs, double rhs, double tolerance,
                           std::string witness) {
  CheckResult r;
  r.label = std::move(label);
  r.equation = std::move(equation);
  r.kind = CheckKind::Identity;
  r.lhs = lhs;
  r.rhs = rhs;
  r.slack = -std::abs(lhs - rhs);
  r.ratio = safe_ratio(lhs, rhs);
  r.tolerance = tolerance;
  r.witness = std::move(witness);
  // NaN on either side fails: !(x <= tol) is true for NaN.
  r.verdict = identity_holds(lhs, rhs, tolerance) ? Verdict::Holds : Verdict::Fails;
  return r;
}

bool identity_holds(double lhs, double rhs, double tolerance) { return std::abs(lhs - rhs) <= tolerance; }

bool at_rounding_level(double lhs, double rhs, double tolerance) {
  return std::abs(rhs) <= tolerance && std::abs(lhs) <= tolerance;
}

bool le_holds(double lhs, double rhs, double tolerance) {
  return at_rounding_level(lhs, rhs, tolerance) || lhs <= rhs + tolerance;  // NaN fails
}

CheckResult check_le(std::string label, std::string equation, double lhs, double rhs, double tolerance,
                     std::string witness) {
  CheckResult r;
  r.label = std::move(label);
  r.equation = std::move(equation);
  r.kind = CheckKind::PathwiseInequality;
  r.lhs = lhs;
  r.rhs = rhs;
  r.slack = rhs - lhs;
  if (!(tolerance >= 0))
    throw std::invalid_argument("check_le(" + r.label + "): tolerance " + std::to_string(tolerance) +
                                " is not a derived tolerance >= 0 (rounding_tolerance)");
  r.tolerance = tolerance;
  // Both sides at rounding level (e.g. a consensus error after mixing by J/n, whose bound is 0):
  // the statement holds trivially; ratio 0 (rather than 0/0 or tiny/0 = inf) so that a trivial
  // instance never hides the worst ratio of the informative ones.
  const bool trivial = at_rounding_level(lhs, rhs, r.tolerance);
  r.ratio = trivial ? 0.0 : safe_ratio(lhs, rhs);
  r.witness = std::move(witness);
  if (trivial) {
    r.verdict = Verdict::Holds;
    r.witness += " (both sides at rounding level: holds trivially)";
  } else if (!le_holds(lhs, rhs, r.tolerance))
    r.verdict = Verdict::Fails;
  else if (lhs > 0 && rhs >= kVacuousFactor * lhs)
    r.verdict = Verdict::Vacuous;
  else if (r.ratio >= kTightRatio)
    r.verdict = Verdict::Tight;
  else
    r.verdict = Verdict::Holds;
  return r;
}

CheckResult check_mean_le(std::string label, std::string equation, const std::vector<double>& lhs,
                          const std::vector<double>& rhs, std::string witness) {
  CheckResult r;
  r.label = std::move(label);
  r.equation = std::move(equation);
  r.kind = CheckKind::MonteCarloInequality;
  r.witness = std::move(witness);
  const std::size_t R = lhs.size();
  r.samples = static_cast<int>(R);
  if (R < 2 || rhs.size() != R) {
    r.verdict = Verdict::NotApplicable;
    r.witness += " (needs >= 2 paired samples)";
    return r;
  }
  double ml = 0, mr = 0, md = 0;
  for (std::size_t k = 0; k < R; ++k) {
    ml += lhs[k];
    mr += rhs[k];
    md += rhs[k] - lhs[k];
  }
  ml /= static_cast<double>(R);
  mr /= static_cast<double>(R);
  md /= static_cast<double>(R);
  double var = 0;
  for (std::size_t k = 0; k < R; ++k) var += (rhs[k] - lhs[k] - md) * (rhs[k] - lhs[k] - md);
  var /= static_cast<double>(R - 1);
  const boost::math::students_t dist(static_cast<double>(R - 1));
  const double q = boost::math::quantile(boost::math::complement(dist, 0.025));
  const double half = q * std::sqrt(var / static_cast<double>(R));
  r.lhs = ml;
  r.rhs = mr;
  r.slack = md;
  r.ci_low = md - half;
  r.ci_high = md + half;
  r.ratio = safe_ratio(ml, mr);
  // Rounding in the sums: R additions of terms of size max(|lhs|, |rhs|).
  r.tolerance =
      4.0 * static_cast<double>(R) * std::numeric_limits<double>::epsilon() * std::max(std::abs(ml), std::abs(mr));
  if (!std::isfinite(r.ci_low) || !std::isfinite(r.ci_high))
    r.verdict = Verdict::Fails;  // NaN / inf in a sample
  else if (r.ci_high < -r.tolerance)
    r.verdict = Verdict::Fails;  // the whole interval below 0
  else if (r.ci_low < -r.tolerance)
    r.verdict = Verdict::Inconclusive;  // 0 and violations both inside it
  else if (ml > 0 && mr >= kVacuousFactor * ml)
    r.verdict = Verdict::Vacuous;
  else if (r.ratio >= kTightRatio)
    r.verdict = Verdict::Tight;
  else
    r.verdict = Verdict::Holds;
  return r;
}

CheckResult check_condition(std::string label, std::string equation, double lhs, double rhs, std::string witness) {
  CheckResult r;
  r.label = std::move(label);
  r.equation = std::move(equation);
  r.kind = CheckKind::Arithmetic;
  r.lhs = lhs;
  r.rhs = rhs;
  r.slack = rhs - lhs;
  r.ratio = safe_ratio(lhs, rhs);
  r.tolerance = 0;  // a condition on exact arithmetic of constants: no rounding allowance
  r.witness = std::move(witness);
  r.evidence = Evidence::Condition;
  r.verdict = lhs <= rhs ? Verdict::Holds : Verdict::Fails;  // NaN fails
  return r;
}

CheckResult not_applicable(std::string label, std::string equation, CheckKind kind, std::string witness, double lhs,
                           double rhs) {
  CheckResult r;
  r.label = std::move(label);
  r.equation = std::move(equation);
  r.kind = kind;
  r.lhs = lhs;
  r.rhs = rhs;
  r.verdict = Verdict::NotApplicable;
  r.witness = std::move(witness);
  return r;
}

}  // namespace mdnpg::proofs_checks
