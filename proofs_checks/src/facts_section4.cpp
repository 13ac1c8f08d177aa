// The small facts of Section 4 used throughout the proofs; none has a LaTeX label:
//   `ascent: Jensen`                     ||dbar^t||^2 <= ||d^t||^2 / n   (step (b) of `eq3`, proved after it)  [PATH]
//   `ascent: norm of 1 (x) x`            ||1_n (x) x||^2 = n ||x||^2                                          [ID]
//   `ascent: norm of I - J/n (x) I`      ||I_{nd} - (J/n) (x) I_d||_2 = 1 (proof of Lemma `errorX`)           [ID]
// Computed on the run's iterates (dbar^t, d^t; x = thetabar^t, ybar^{t+1}, dbar^t) and, for the
// norm, on the nd x nd matrix built explicitly and eigen-decomposed (it is symmetric).
// The last fact needs n >= 2: for n = 1 the matrix is 0 (norm 0), NotApplicable; the proofs only
// use it as ||(I - J/n (x) I) a|| <= ||a||, which holds for every n.
// Tolerances: Jensen default [PATH]; ||1 (x) x||^2 is a sum of n d squares against n times a sum
// of d squares: 2 n d u n ||x||^2; the spectral norm from a symmetric eigensolver: 16 nd u.
#include <Eigen/Eigenvalues>

#include "ascent_terms.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {
using namespace ascent_detail;
}  // namespace

std::vector<CheckResult> check_jensen_dbar(const RunInstance& r, double n_claimed) {
  std::vector<CheckResult> out;
  for (const auto& st : r.states) {
    const double n = n_claimed > 0 ? n_claimed : static_cast<double>(st.d.cols());
    // A mean over the n columns and a squared norm over d entries a side: m = n + d + 2 on terms
    // up to ||d||^2 / n (equality when the columns coincide, n = 1 included).
    const double rhs = st.d.squaredNorm() / n;
    out.push_back(check_le("ascent: Jensen", "||dbar^t||^2 <= ||d^t||^2/n", st.d.rowwise().mean().squaredNorm(), rhs,
                           rounding_tolerance(n + static_cast<double>(st.d.rows()) + 2, rhs), where(r, st.t)));
  }
  return out;
}

CheckResult check_ones_kron_norm(const Eigen::VectorXd& x, int copies, int n_claimed, std::string witness) {
  const Eigen::VectorXd stacked = x.replicate(copies, 1);  // 1_copies (x) x
  const double rhs = n_claimed * x.squaredNorm();
  const double tol =
      2.0 * static_cast<double>(stacked.size()) * tol::kUnitRoundoff * std::max(rhs, stacked.squaredNorm()) + 1e-300;
  return check_identity("ascent: norm of 1 (x) x", "||1_n (x) x||^2 = n ||x||^2", stacked.squaredNorm(), rhs, tol,
                        std::move(witness));
}

std::vector<CheckResult> check_ones_kron_norm(const RunInstance& r) {
  std::vector<CheckResult> out;
  const int n = static_cast<int>(r.W.rows());
  for (const auto& st : r.states) {
    out.push_back(check_ones_kron_norm(st.theta.rowwise().mean(), n, n, where(r, st.t) + ", x = thetabar^t"));
    out.push_back(check_ones_kron_norm(st.y.rowwise().mean(), n, n, where(r, st.t) + ", x = ybar^{t+1}"));
    out.push_back(check_ones_kron_norm(st.d.rowwise().mean(), n, n, where(r, st.t) + ", x = dbar^t"));
  }
  return out;
}

Eigen::MatrixXd centering_operator(int n, int d) {
  const Eigen::Index N = static_cast<Eigen::Index>(n) * d;
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(N, N);
  // (J/n) (x) I_d: block (i, j) is I_d / n.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) P.block(i * d, j * d, d, d).diagonal().array() -= 1.0 / n;
  return P;
}

CheckResult check_centering_norm(const Eigen::MatrixXd& P, int n, std::string witness) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P, Eigen::EigenvaluesOnly);
  const double norm = es.eigenvalues().cwiseAbs().maxCoeff();
  if (n < 2)
    return not_applicable("ascent: norm of I - J/n (x) I", "||I_{nd} - (J/n) (x) I_d||_2 = 1", CheckKind::Identity,
                          witness + " (n = 1: I - J/n = 0, the norm is 0; only the bound <= 1 the proofs use holds)",
                          norm, 1.0);
  return check_identity("ascent: norm of I - J/n (x) I", "||I_{nd} - (J/n) (x) I_d||_2 = 1", norm, 1.0,
                        16.0 * static_cast<double>(P.rows()) * tol::kUnitRoundoff, std::move(witness));
}

std::vector<CheckResult> check_centering_norm(const RunInstance& r) {
  const int n = static_cast<int>(r.W.rows()), d = r.models.parametrization->num_params();
  return {check_centering_norm(centering_operator(n, d), n,
                               r.description + "; n = " + std::to_string(n) + ", d = " + std::to_string(d))};
}

}  // namespace mdnpg::proofs_checks
