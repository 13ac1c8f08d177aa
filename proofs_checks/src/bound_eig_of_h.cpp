// `eig of H` (after Assumption `assumption 4`): 1/G I <= H_i^t <= 1/mu_F I, resting on
// ||F(theta)|| <= G; checked as lambda_max(F_i(theta_i^t)) <= G from the exact Fisher (`def fim`)
// of every agent at every iterate, and, for the damped preconditioner, lambda_max(F) + eps <= G
// (the lower eigenvalue bound of H = (F + eps I)^{-1} the proofs use).
#include "mdnpg/proofs_checks/checks.hpp"

namespace mdnpg::proofs_checks {

namespace {
/// lambda_max of an exact Fisher: its entries are DP values (dp_chain roundings each, on terms up
/// to ||F|| <= G), then a backward-stable symmetric eigensolver (|error| <= p(d) u ||F||, p ~ d^2
/// for the tridiagonal QR, Golub and Van Loan 8.3) on blocks of at most d parameters.
double fisher_eig_tolerance(const RunInstance& r, double G) {
  const double d = r.models.parametrization->num_params();
  return rounding_tolerance(dp_chain(r) + d * d + 1, G);
}

/// For tabular softmax each state block of F is d(s) (diag(pi_s) - pi_s pi_s^T) with d(s) <= 1,
/// whose eigenvalues are at most 1/2: lambda_max(F) <= 1/2 whatever theta. A bound G >= 1/2 + extra
/// therefore holds on every run (structural), with the threshold in the note.
constexpr double kTabularFisherNormBound = 0.5;
CheckResult fisher_bound(CheckResult res, const RunInstance& r, double extra, double G, const std::string& what) {
  if (r.models.parametrization->kind() != tabular::PolicyKind::TabularSoftmax || r.models.factored ||
      !(kTabularFisherNormBound + extra <= G))
    return res;
  return as_structural(std::move(res), "lambda_max(F) <= 1/2 for tabular softmax at every theta, and 1/2" + what +
                                           " <= G = " + format_value(G) + ": it can fail only when G < 1/2" + what);
}
}  // namespace

std::vector<CheckResult> check_eig_of_h(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double tol = fisher_eig_tolerance(r, c.G);
  for (const auto& st : r.states)
    for (Eigen::Index i = 0; i < st.exact.agent.rows(); ++i)
      out.push_back(
          fisher_bound(check_le("eig of H", "lambda_max(F_i) + eps <= G, so 1/G <= eig(H_i) <= 1/mu_F",
                                st.exact.agent(i, 1) + c.mu_F, c.G, tol,
                                r.description + "; t = " + std::to_string(st.t) + ", agent " + std::to_string(i)),
                       r, c.mu_F, c.G, " + eps (" + format_value(0.5 + c.mu_F) + ")"));
  return out;
}

}  // namespace mdnpg::proofs_checks

namespace mdnpg::proofs_checks {

std::vector<CheckResult> check_fisher_norm_le_G(const RunInstance& r, const PaperConstants& c) {
  // ||F(theta)|| <= G as the paper proves it after `eig of H` (undamped Fisher of `def fim`).
  std::vector<CheckResult> out;
  for (const auto& st : r.states)
    for (Eigen::Index i = 0; i < st.exact.agent.rows(); ++i)
      out.push_back(
          fisher_bound(check_le("eig of H: ||F|| <= G", "||F_i(theta_i^t)||_2 <= G (undamped exact Fisher)",
                                st.exact.agent(i, 1), c.G, fisher_eig_tolerance(r, c.G),
                                r.description + "; t = " + std::to_string(st.t) + ", agent " + std::to_string(i)),
                       r, 0.0, c.G, ""));
  return out;
}

}  // namespace mdnpg::proofs_checks
