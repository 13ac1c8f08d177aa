// Lemma 1 (label `lemma 1`, Proposition 5.2 of Xu et al.), part (i): "Under Assumption 2.3, the
// objective function V(theta) is L-smooth with L = H(M + HG)/(1 - gamma)." (With rewards in
// [-R, R] the constant scales to L = R H (M + H G)/(1 - gamma); R = 1 is the paper's.)
//
// Computed: the exact Hessian of each V_j (value_hessian: forward-mode dual
// numbers through the exact policy gradient, no step size) and of V = (1/n) sum_j V_j, symmetrised,
// spectral norm by the symmetric eigen-solver, at every iterate theta_i^t and at probe theta
// (random, entries up to +-1, 10, 100); and ||grad V(x) - grad V(x')|| <= L ||x - x'|| for the
// pairs (theta_i^t, theta_i^{t+1}) and (theta_0^t, theta_{n-1}^t), with the exact gradient. The
// tolerances are the rounding of the DP chains (rounding_tolerance(dp_chain + ..., L), derived beside each call).
// What it can show: whether L bounds the curvature where evaluated, and by how much (the ratio: L
// is a worst case over all theta, so a large margin means a vacuous constant, which then enters
// every step-size condition). What it cannot show: the sup over all theta.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

namespace {
struct HessNorms {
  double global = 0;     // ||Hess V||
  double max_local = 0;  // max_j ||Hess V_j||
  int argmax_local = 0;
};
double sym_norm(const Eigen::MatrixXd& H) {
  const Eigen::MatrixXd S = 0.5 * (H + H.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}
HessNorms hessian_norms(const std::vector<tabular::TabularMdp>& mdps, const tabular::SoftmaxParametrization& par,
                        const std::vector<double>& theta) {
  const std::shared_ptr<const tabular::SoftmaxParametrization> p(&par, [](const tabular::SoftmaxParametrization*) {});
  const tabular::SoftmaxPolicy<double> pol(p, theta);
  const Eigen::Index d = par.num_params();
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(d, d);
  HessNorms out;
  for (std::size_t j = 0; j < mdps.size(); ++j) {
    const auto h = tabular::value_hessian(mdps[j], pol);
    const Eigen::MatrixXd Hj =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(h.data(), d, d);
    sum += Hj;
    const double nj = sym_norm(Hj);
    if (nj > out.max_local) {
      out.max_local = nj;
      out.argmax_local = static_cast<int>(j);
    }
  }
  out.global = sym_norm(sum / static_cast<double>(mdps.size()));
  return out;
}
Eigen::VectorXd global_gradient(const RunInstance& r, const std::vector<double>& theta) {
  const auto pol = policy(r, theta);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(theta.size()));
  for (const auto& m : r.models.mdps) {
    const auto gj = tabular::policy_gradient(m, pol);
    g += Eigen::Map<const Eigen::VectorXd>(gj.data(), static_cast<Eigen::Index>(gj.size()));
  }
  return g / static_cast<double>(r.models.mdps.size());
}
}  // namespace

double value_hessian_norm(const std::vector<tabular::TabularMdp>& mdps, const tabular::SoftmaxParametrization& par,
                          const std::vector<double>& theta) {
  return hessian_norms(mdps, par, theta).global;
}

std::vector<CheckResult> check_lemma_1_i(const RunInstance& r, double L, const ProbeOptions& p) {
  std::vector<CheckResult> out;
  const auto& par = *r.models.parametrization;
  const auto its = iterates(r);
  // Hessian entries: the forward-mode DP of the gradient (dp_chain roundings), then a symmetric
  // eigensolver on the d x d matrix (p(d) ~ d^2, Golub and Van Loan 8.3), terms up to L.
  const double d = par.num_params();
  const double hess_tol = rounding_tolerance(dp_chain(r) + d * d + 2, L);
  auto add = [&](const HessNorms& h, const std::string& w) {
    out.push_back(check_le("lemma 1 (i)", "||Hess V(theta)||_2 <= L, V = (1/n) sum_j V_j", h.global, L, hess_tol,
                           w + ", L = " + format_value(L)));
    out.push_back(check_le("lemma 1 (i)", "max_j ||Hess V_j(theta)||_2 <= L", h.max_local, L, hess_tol,
                           w + ", max at V_" + std::to_string(h.argmax_local) + ", L = " + format_value(L)));
  };
  for (std::size_t t = 0; t < its.size(); ++t) {
    HessNorms worst;
    int wi = 0;
    for (Eigen::Index i = 0; i < its[t]->cols(); ++i) {
      // At t = 0 every copy is theta^0: one evaluation suffices.
      if (t == 0 && i > 0 && (its[t]->col(i) - its[t]->col(0)).norm() == 0.0) continue;
      const auto h = hessian_norms(r.models.mdps, par, column(*its[t], i));
      if (h.global > worst.global) wi = static_cast<int>(i);
      worst.global = std::max(worst.global, h.global);
      if (h.max_local > worst.max_local) {
        worst.max_local = h.max_local;
        worst.argmax_local = h.argmax_local;
      }
    }
    add(worst,
        r.description + "; iterate t = " + std::to_string(t) + " (||Hess V|| max at agent " + std::to_string(wi) + ")");
  }
  const auto probes = probe_thetas(par.num_params(), p);
  for (std::size_t k = 0; k < probes.size(); ++k)
    add(hessian_norms(r.models.mdps, par, probes[k]),
        r.description + "; probe theta #" + std::to_string(k) + " (seed " + std::to_string(p.seed) +
            ", |theta|_inf <= " + format_value(p.scales[k / static_cast<std::size_t>(std::max(1, p.per_scale))]) + ")");
  // Gradient Lipschitz on pairs of iterates.
  std::vector<std::vector<Eigen::VectorXd>> grads(its.size());
  for (std::size_t t = 0; t < its.size(); ++t)
    for (Eigen::Index i = 0; i < its[t]->cols(); ++i) grads[t].push_back(global_gradient(r, column(*its[t], i)));
  for (std::size_t t = 0; t < its.size(); ++t) {
    const auto n = its[t]->cols();
    auto pair = [&](std::size_t t2, Eigen::Index i, Eigen::Index j, const std::string& name) {
      const double dg = (grads[t][static_cast<std::size_t>(i)] - grads[t2][static_cast<std::size_t>(j)]).norm();
      const double dx = (its[t]->col(i) - its[t2]->col(j)).norm();
      out.push_back(check_le("lemma 1 (i)", "||grad V(x) - grad V(x')|| <= L ||x - x'|| on pairs of iterates", dg,
                             L * dx,
                             // two DP gradients, a difference and a norm over d: m = dp_chain + d + 3
                             rounding_tolerance(dp_chain(r) + d + 3, L * dx),
                             r.description + "; pair " + name + ", ||x - x'|| = " + format_value(dx)));
    };
    if (t + 1 < its.size())
      for (Eigen::Index i = 0; i < n; ++i)
        pair(t + 1, i, i,
             "(theta_" + std::to_string(i) + "^" + std::to_string(t) + ", theta_" + std::to_string(i) + "^" +
                 std::to_string(t + 1) + ")");
    if (n > 1)
      pair(t, 0, n - 1,
           "(theta_0^" + std::to_string(t) + ", theta_" + std::to_string(n - 1) + "^" + std::to_string(t) + ")");
  }
  return out;
}

}  // namespace mdnpg::proofs_checks
