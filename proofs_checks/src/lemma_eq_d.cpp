// `eq d` (inside the proof of Lemma `errorX`):
//   ||d^t - 1 (x) dbar^t||^2 <= (G^2 / (2 mu_F^2)) ||d^t||^2 + (2 / mu_F^2) ||y^{t+1} - 1 (x) ybar^{t+1}||^2,
// using 1/G I <= H_i^t <= 1/mu_F I (`eig of H`). Pathwise, every t, no step-size condition.
// Exact from the run's d^t and y^{t+1}; the constants come from paper_constants (mu_F = eps of
// F + eps I, G = 2 per softmax block).
#include "mdnpg/proofs_checks/checks.hpp"

namespace mdnpg::proofs_checks {

std::vector<CheckResult> check_eq_d(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  for (const auto& st : r.states) {
    const double lhs = core::consensus_error(st.d);
    const double rhs =
        c.G * c.G / (2 * c.mu_F * c.mu_F) * st.d.squaredNorm() + 2 / (c.mu_F * c.mu_F) * core::consensus_error(st.y);
    // Consensus errors and squared norms of d x n matrices (a mean over n, a sum over the n d
    // entries: n + n d + 1 roundings each), three of them, and products of constants: m = 3 (n + n d + 1) + 10.
    const double n = static_cast<double>(st.d.cols()), nd = static_cast<double>(st.d.size());
    out.push_back(check_le("eq d", "||d - 1 dbar||^2 <= G^2/(2 mu_F^2) ||d||^2 + 2/mu_F^2 ||y - 1 ybar||^2", lhs, rhs,
                           rounding_tolerance(3 * (n + nd + 1) + 10, std::max(lhs, rhs)),
                           r.description + "; t = " + std::to_string(st.t)));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks
