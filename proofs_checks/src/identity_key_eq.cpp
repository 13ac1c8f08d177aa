// `key eq` (Section `section proofs`, printed as an unnumbered relation before Lemma `lemma ascent`;
// version of the paper): for any a in R^{nd},
//   ||((W - J/n) (x) I_d) a|| = ||((W - J/n) (x) I_d)(a - 1_n (x) abar)||.
// It holds as a vector identity, since ((W - J/n) (x) I)(1 (x) x) = (W 1 - 1) (x) x, i.e. it needs
// only W 1 = 1 (row-stochastic W). Computed exactly from the run's iterates; nothing is sampled.
// Cannot show: nothing beyond the identity (no constants involved).
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {

std::vector<CheckResult> check_key_eq(const RunInstance& r) {
  std::vector<CheckResult> out;
  const auto n = r.W.rows();
  const Eigen::MatrixXd Wc = r.W - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  // Structural when W 1 = 1 (to rounding): then it holds for every a, so the run's iterates add
  // nothing; it can fail only for a W whose rows do not sum to 1.
  const double row_defect = (r.W.rowwise().sum().array() - 1.0).abs().maxCoeff();
  const bool stochastic = row_defect <= 4.0 * static_cast<double>(n) * tol::kUnitRoundoff;
  const std::string why =
      "((W - J/n) (x) I)(1 (x) x) = (W 1 - 1) (x) x = 0 for every x when W 1 = 1 (max |W 1 - 1| = " +
      format_value(row_defect) + "): holds for any a; it fails only for W 1 != 1";
  for (const auto& st : r.states)
    for (const auto* X : {&st.theta, &st.y, &st.d}) {
      const Eigen::MatrixXd lhs = *X * Wc.transpose();
      const Eigen::MatrixXd rhs = (X->colwise() - X->rowwise().mean()) * Wc.transpose();
      // Each entry is an n-term sum (plus the mean's n-term sum): rounding <= 4 n u |Wc| |X| per
      // entry; in norm <= 4 n u ||Wc||_F ||X||_F.
      const double tol = 4.0 * static_cast<double>(n) * tol::kUnitRoundoff * Wc.norm() * X->norm() + 1e-300;
      const char* which = X == &st.theta ? "theta^t" : X == &st.y ? "y^{t+1}" : "d^t";
      auto res = check_identity("key eq", "((W - J/n) (x) I) a = ((W - J/n) (x) I)(a - 1 (x) abar)", (lhs - rhs).norm(),
                                0.0, tol, r.description + "; t = " + std::to_string(st.t) + ", a = " + which);
      out.push_back(stochastic ? as_structural(std::move(res), why) : std::move(res));
    }
  return out;
}

}  // namespace mdnpg::proofs_checks
