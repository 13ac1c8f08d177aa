// Assumption 2.6 (label `assumption 4`): "Let F(theta) in R^{d x d} be the FIM defined in
// (def fim). There exists a constant mu_F > 0 such that F(theta) >= mu_F I_d for all theta."
// The Remark after it: "this assumption can be always satisfied if we use F + eps I_d for eps > 0
// instead of F as the precondition matrix."
//
// Computed: the exact horizon-averaged Fisher F_i(theta_i^t) of agent i at every
// iterate (fisher_information_horizon_averaged, dense), its eigenvalues (symmetric eigen-solver,
// backward error <= 16 d u lambda_max: the tolerance), and the residual ||F v|| / ||v|| of the
// indicator v of each (state, agent block) of parameters: each per-state block
// c_s (diag pi_s - pi_s pi_s^T) annihilates the all-ones vector, so the undamped tabular softmax
// Fisher is singular at EVERY theta (identity to 0, tolerance 8 A u lambda_max). Three results per
// agent and t: undamped lambda_min(F) >= mu (fails: the finding), the null-vector identity (its
// proof), and damped lambda_min(F + eps I) >= mu (holds, tight, for mu = eps).
// What it can show: the assumption is false for the paper's own parametrisation, and the damped
// preconditioner meets it with mu_F = eps exactly. What it cannot show: anything about
// parametrisations other than the run's.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

namespace {
Eigen::MatrixXd dense_fisher(const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& policy) {
  const auto F = tabular::fisher_information_horizon_averaged(mdp, policy);
  const auto v = F.to_dense();
  const Eigen::Index d = F.dim;
  Eigen::MatrixXd M(d, d);
  for (Eigen::Index i = 0; i < d; ++i)
    for (Eigen::Index j = 0; j < d; ++j) M(i, j) = v[static_cast<std::size_t>(i * d + j)];
  return M;
}
}  // namespace

std::pair<double, double> fisher_eigen_range(const tabular::TabularMdp& mdp,
                                             const tabular::SoftmaxPolicy<double>& policy) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_fisher(mdp, policy), Eigen::EigenvaluesOnly);
  return {es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff()};
}

double fisher_null_residual(const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& policy) {
  const auto F = tabular::fisher_information_horizon_averaged(mdp, policy);
  const auto& par = policy.parametrization();
  double worst = 0;
  for (int s = 0; s < par.num_states(); ++s)
    for (const auto& blk : par.agent_blocks()) {
      std::vector<double> v(static_cast<std::size_t>(F.dim), 0.0);
      int count = 0;
      for (int k : par.support(s))
        if (k >= blk.offset && k < blk.offset + blk.size) {
          v[static_cast<std::size_t>(k)] = 1.0;
          ++count;
        }
      if (count == 0) continue;
      const auto Fv = F.apply(v);
      double n2 = 0;
      for (double x : Fv) n2 += x * x;
      worst = std::max(worst, std::sqrt(n2 / count));
    }
  return worst;
}

std::vector<CheckResult> check_assumption_4(const RunInstance& r, double mu, double eps) {
  std::vector<CheckResult> out;
  const double u = std::numeric_limits<double>::epsilon() / 2;
  const auto d = static_cast<double>(r.models.parametrization->num_params());
  const double A = r.models.parametrization->num_actions();
  for (const auto& st : r.states)
    for (Eigen::Index i = 0; i < st.theta.cols(); ++i) {
      const auto& mdp = r.models.mdps[static_cast<std::size_t>(i)];
      const auto pol = policy(r, column(st.theta, i));
      const auto [lmin, lmax] = fisher_eigen_range(mdp, pol);
      const double tol = 16.0 * d * u * std::max(lmax, 1e-300);
      const std::string w = r.description + "; t = " + std::to_string(st.t) + ", agent " + std::to_string(i) +
                            ", lambda(F_i) in [" + format_value(lmin) + ", " + format_value(lmax) + "]";
      out.push_back(check_le("assumption 4", "F undamped: mu_F I <= F_i(theta_i^t), i.e. mu_F <= lambda_min(F_i)", mu,
                             lmin, tol, w + ", mu_F = " + format_value(mu)));
      out.push_back(check_identity(
          "assumption 4", "F_i v = 0 for the indicator v of each (state, agent block): F is singular at every theta",
          fisher_null_residual(mdp, pol), 0.0, 8.0 * A * u * lmax, w));
      // A Fisher is positive semidefinite, so lambda_min(F_i) + eps >= eps = mu_F for every theta:
      // the damped form cannot fail at mu_F <= eps (it could only if mu_F > eps were claimed).
      auto damped =
          check_le("assumption 4", "F + eps I (damped): mu_F <= lambda_min(F_i + eps I) = lambda_min(F_i) + eps", mu,
                   lmin + eps, tol + 4 * u * eps, w + ", mu_F = " + format_value(mu) + ", eps = " + format_value(eps));
      out.push_back(mu <= eps ? as_structural(std::move(damped),
                                              "lambda_min(F + eps I) >= eps for any PSD F, and mu_F = " +
                                                  format_value(mu) + " <= eps: it can fail only for mu_F > eps")
                              : std::move(damped));
    }
  return out;
}

}  // namespace mdnpg::proofs_checks
