// Small helpers shared by the path group's check files (not part of the public header). Numbers
// in witnesses: mdnpg::format_general (6 significant digits); NotApplicable results:
// not_applicable of check_result.hpp.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "mdnpg/proofs_checks/path_checks.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::proofs_checks::path_detail {

inline constexpr double kU = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff

inline CheckResult conditional(CheckResult r) {
  r.kind = CheckKind::ConditionalInequality;
  return r;
}

inline std::string at(const RunInstance& r, int t) { return r.description + "; t = " + std::to_string(t); }

/// The rounding of one printed proof step on a run's iterates (lemma_error_x_steps.cpp,
/// lemma_tracking_steps.cpp): consensus errors and norms of d x n matrices (n + n d + 1 roundings
/// each), the mixing products (n more per entry), a dozen of them with products of constants:
/// m = 12 (2n + n d + 1) + 40, on the step's largest term `scale`.
inline double proof_step_tolerance(const RunInstance& r, double scale) {
  const double n = static_cast<double>(r.W.rows()), d = r.models.parametrization->num_params();
  return rounding_tolerance(12 * (2 * n + n * d + 1) + 40, scale);
}

}  // namespace mdnpg::proofs_checks::path_detail
