#include "mdnpg/proofs_checks/check_result.hpp"

#include <cmath>
#include <limits>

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
  }
  return "?";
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
  r.verdict = std::abs(lhs - rhs) <= tolerance ? Verdict::Holds : Verdict::Fails;
  return r;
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
  r.tolerance = tolerance >= 0 ? tolerance : 1e-12 * std::abs(rhs) + 1e-14;
  // Both sides at rounding level (e.g. a consensus error after mixing by J/n, whose bound is 0):
  // equality, ratio 1, rather than 0/0 or tiny/0 = inf.
  r.ratio = (std::abs(rhs) <= r.tolerance && std::abs(lhs) <= r.tolerance) ? 1.0 : safe_ratio(lhs, rhs);
  r.witness = std::move(witness);
  if (!(lhs <= rhs + r.tolerance)) r.verdict = Verdict::Fails;
  else if (lhs > 0 && rhs >= 1e3 * lhs) r.verdict = Verdict::Vacuous;
  else if (r.ratio >= 1.0 - 1e-6) r.verdict = Verdict::Tight;
  else r.verdict = Verdict::Holds;
  return r;
}

}  // namespace mdnpg::proofs_checks
