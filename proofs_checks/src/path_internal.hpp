// Small helpers shared by the path group's check files (not part of the public header).
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "mdnpg/proofs_checks/path_checks.hpp"

namespace mdnpg::proofs_checks::path_detail {

inline constexpr double kU = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff

inline std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

inline CheckResult not_applicable(std::string label, std::string equation, CheckKind kind, std::string witness) {
  CheckResult na;
  na.label = std::move(label);
  na.equation = std::move(equation);
  na.kind = kind;
  na.lhs = NAN;
  na.rhs = NAN;
  na.verdict = Verdict::NotApplicable;
  na.witness = std::move(witness);
  return na;
}

inline CheckResult conditional(CheckResult r) {
  r.kind = CheckKind::ConditionalInequality;
  return r;
}

inline std::string at(const RunInstance& r, int t) { return r.description + "; t = " + std::to_string(t); }

}  // namespace mdnpg::proofs_checks::path_detail
