// Internal helpers of the assumption group (not installed): iterate lists, policies, norms.
// Numbers in witnesses: mdnpg::format_value; NotApplicable results: not_applicable of
// check_result.hpp.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/policy.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::proofs_checks::assume_detail {

inline std::vector<double> column(const Eigen::MatrixXd& X, Eigen::Index i) {
  return std::vector<double>(X.col(i).data(), X.col(i).data() + X.rows());
}
inline tabular::SoftmaxPolicy<double> policy(const RunInstance& r, const std::vector<double>& theta) {
  return tabular::SoftmaxPolicy<double>(r.models.parametrization, theta);
}
/// theta^t for t = 0..T+1 (the last is theta_final), each d x n.
inline std::vector<const Eigen::MatrixXd*> iterates(const RunInstance& r) {
  std::vector<const Eigen::MatrixXd*> out;
  for (const auto& st : r.states) out.push_back(&st.theta);
  if (r.theta_final.size() > 0) out.push_back(&r.theta_final);
  return out;
}
/// The rounding allowance of Var(omega) = E[omega^2] - 1 from the log-space moment DP (omega_variance):
/// 8 H S A u (1 + Var), the cancellation in E[omega^2] - 1 on terms up to 1 + Var.
inline double omega_variance_tolerance(const tabular::TabularMdp& mdp, double var) {
  return 8.0 * mdp.horizon() * mdp.num_states() * mdp.num_actions() * kUnitRoundoff * (1 + var);
}

inline double norm(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return std::sqrt(s);
}
inline double dist(const std::vector<double>& x, const std::vector<double>& y) {
  double s = 0;
  for (std::size_t k = 0; k < x.size(); ++k) s += (x[k] - y[k]) * (x[k] - y[k]);
  return std::sqrt(s);
}
}  // namespace mdnpg::proofs_checks::assume_detail
