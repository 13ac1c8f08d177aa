// `eq limit` and `eq discounted FIM` (Section 2.1.3).
//   eq limit: F = lim_{H->inf} (1/H) E[sum_{h<H} psi psi^T], "equivalent to" E_{s~d^pi, a~pi}[psi psi^T]
//             with d^pi the stationary state distribution;
//   eq discounted FIM: F = E[sum_{h>=0} gamma^h psi psi^T]
//             = E_{H~Geo(1-gamma)}[E[sum_{h<H} psi psi^T | H]] = E_{s~d_rho, a~pi}[psi psi^T],
//             d_rho(s) = (1-gamma) sum_h gamma^h P(s^h = s).
// Averaged case: F_H = fisher_information_horizon_averaged on the model with horizon H = 2^k
// (k = 4..11; the dynamics continued), F_stat = sum_s d^pi(s) sum_a pi(a|s) psi psi^T with d^pi the
// Perron eigenvector of P_pi^T (not applicable when d^pi is not unique, i.e. another eigenvalue of
// modulus 1, or when |lambda_2|^H > 1e-6 at the largest H). (1/H) sum_h d_h - d^pi = C/H + O(|lambda_2|^H/H),
// so the Richardson limit 2 F_{2H} - F_H removes the 1/H term: checked against F_stat with a
// tolerance 8 H (nnz + 8) u (the propagation of d_h) + |lambda_2|^H; the rate H ||F_H - F_stat||
// is reported. Negative control: another target distribution (rho0).
// Discounted case: F_disc (tabular::fisher_information_discounted, the series as written), the
// Geo mixture sum_{k>=1} (1-gamma) gamma^{k-1} k F_k (Geo on {1, 2, ...}; F_k from the model with
// horizon k, truncated where the tail is < 1e-13), and factor E_{d_rho}[psi psi^T] with d_rho from
// tabular::discounted_state_visitation, factor = 1 (the paper) or 1/(1-gamma) (corrected).
// What it cannot show: non-stationary (time-varying) models; Geo on {0, 1, ...} would add a factor gamma.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// sum_s q(s) sum_a pi(a|s) psi(s,a) psi(s,a)^T.
Eigen::MatrixXd state_weighted_fisher(const tabular::SoftmaxPolicy<double>& pol, const Eigen::VectorXd& q) {
  const auto d = static_cast<Eigen::Index>(pol.num_params());
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(d, d);
  std::vector<double> pi(static_cast<std::size_t>(pol.num_actions()));
  for (int s = 0; s < pol.num_states(); ++s) {
    pol.probabilities(s, pi.data());
    for (int a = 0; a < pol.num_actions(); ++a) {
      const auto sc = pol.score(s, a);
      const Eigen::Map<const Eigen::VectorXd> psi(sc.data(), d);
      F += q(s) * pi[static_cast<std::size_t>(a)] * psi * psi.transpose();
    }
  }
  return F;
}

Eigen::MatrixXd state_transition(const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& pol) {
  const int S = mdp.num_states();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(S, S);
  std::vector<double> pi(static_cast<std::size_t>(mdp.num_actions()));
  for (int s = 0; s < S; ++s) {
    pol.probabilities(s, pi.data());
    for (int a = 0; a < mdp.num_actions(); ++a)
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
        P(s, mdp.next_state(k)) += pi[static_cast<std::size_t>(a)] * mdp.probability(k);
  }
  return P;
}

/// |lambda_2| of P_pi (second largest modulus) and the count of eigenvalues of modulus ~1.
std::pair<double, int> second_eigenvalue(const Eigen::MatrixXd& P) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(P, false);
  std::vector<double> mods;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) mods.push_back(std::abs(es.eigenvalues()(k)));
  std::sort(mods.rbegin(), mods.rend());
  const double thr = 1 - 1e3 * static_cast<double>(P.rows()) * std::numeric_limits<double>::epsilon();
  const int ones = static_cast<int>(std::count_if(mods.begin(), mods.end(), [&](double m) { return m >= thr; }));
  return {mods.size() > 1 ? mods[1] : 0.0, ones};
}

}  // namespace

Eigen::VectorXd stationary_distribution(const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& policy) {
  const Eigen::MatrixXd P = state_transition(mdp, policy);
  if (second_eigenvalue(P).second != 1) return {};
  const Eigen::EigenSolver<Eigen::MatrixXd> es(P.transpose());
  Eigen::Index best = 0;
  for (Eigen::Index k = 1; k < es.eigenvalues().size(); ++k)
    if (std::abs(es.eigenvalues()(k) - 1.0) < std::abs(es.eigenvalues()(best) - 1.0)) best = k;
  Eigen::VectorXd v = es.eigenvectors().col(best).real();
  v /= v.sum();
  return v.cwiseMax(0.0) / v.cwiseMax(0.0).sum();
}

std::vector<CheckResult> check_fim_limit(const std::vector<ModelPoint>& points,
                                         const std::function<Eigen::VectorXd(const ModelPoint&)>& target) {
  const std::string label = "eq limit";
  const std::string eq =
      "lim_H (1/H) E[sum_{h<H} psi psi^T] = E_{s~d^pi, a~pi}[psi psi^T] (Richardson limit 2F_{2H} - F_H, H = 1024)";
  std::vector<CheckResult> out;
  for (const auto& pt : points) {
    const auto pol = pt.policy();
    const Eigen::MatrixXd P = state_transition(pt.mdp, pol);
    const auto [l2, ones] = second_eigenvalue(P);
    const int Hbig = 2048;
    Eigen::VectorXd dpi = target ? target(pt) : stationary_distribution(pt.mdp, pol);
    if (ones != 1 || dpi.size() == 0 || std::pow(l2, Hbig / 2) > 1e-6) {
      out.push_back(not_applicable(
          label, eq, CheckKind::Identity,
          pt.where + ": the stationary distribution is not unique or mixing is too slow (eigenvalues of modulus 1: " +
              std::to_string(ones) + ", |lambda_2| = " + format_value(l2) + ")",
          0, 0));
      continue;
    }
    const Eigen::MatrixXd Fs = state_weighted_fisher(pol, dpi);
    std::string rate;
    Eigen::MatrixXd Fh, F2h;
    for (int H = 16; H <= Hbig; H *= 2) {
      const Eigen::MatrixXd F = dense_fisher(tabular::fisher_information_horizon_averaged(pt.mdp.with_horizon(H), pol));
      rate += (rate.empty() ? "" : ", ") + std::to_string(H) + ": " + format_value(H * (F - Fs).cwiseAbs().maxCoeff());
      if (H == Hbig / 2) Fh = F;
      if (H == Hbig) F2h = F;
    }
    const double res = (2 * F2h - Fh - Fs).cwiseAbs().maxCoeff();
    const double tol =
        8.0 * Hbig * (static_cast<double>(pt.mdp.num_entries()) + 8) * tol::kUnitRoundoff + 4 * std::pow(l2, Hbig / 2);
    out.push_back(check_identity(label, eq, res, 0.0, tol,
                                 pt.where + "; |lambda_2(P_pi)| = " + format_value(l2) +
                                     "; rate H max|F_H - F_stat| at H = " + rate +
                                     (target ? "; target distribution supplied by the caller" : "")));
  }
  return out;
}

std::vector<CheckResult> check_discounted_fim(const std::vector<ModelPoint>& points, bool corrected_factor) {
  const std::string label = "eq discounted FIM";
  std::vector<CheckResult> out;
  const double u = tol::kUnitRoundoff;
  for (const auto& pt : points) {
    const auto pol = pt.policy();
    const double g = pt.mdp.gamma();
    if (!(g < 1)) continue;
    const Eigen::MatrixXd Fd = dense_fisher(tabular::fisher_information_discounted(pt.mdp, pol));
    const int K = static_cast<int>(std::ceil(std::log(1e-16 * (1 - g)) / std::log(g))) + 1;
    const double nnz = static_cast<double>(pt.mdp.num_entries());
    // Truncation 1e-13 (library tail) and the propagation of d_h over K steps, 8 K (nnz + 8) u /(1-gamma).
    const double tol = 2e-13 + 8.0 * K * (nnz + 8) * u / (1 - g);
    const std::vector<double> dr = tabular::discounted_state_visitation(pt.mdp, pol);
    const Eigen::VectorXd drho = Eigen::Map<const Eigen::VectorXd>(dr.data(), static_cast<Eigen::Index>(dr.size()));
    const Eigen::MatrixXd Fr = state_weighted_fisher(pol, drho);
    const double factor = corrected_factor ? 1 / (1 - g) : 1.0;
    const double ratio = Fd.norm() / Fr.norm();
    const std::string stated =
        corrected_factor ? "E[sum_h gamma^h psi psi^T] = (1/(1-gamma)) E_{s~d_rho}[psi psi^T] (corrected factor)"
                         : "E[sum_h gamma^h psi psi^T] = E_{s~d_rho}[psi psi^T] (as written)";
    // F_disc and d_rho are both built on tabular's discounted_occupancy: one route, so this
    // comparison is a consistency check; the Geo route below is the independent one.
    out.push_back(as_consistency(
        check_identity(label, stated, (Fd - factor * Fr).cwiseAbs().maxCoeff(), 0.0, tol * factor,
                       pt.where + "; ||F_disc||_F / ||E_{d_rho}[psi psi^T]||_F = " + format_value(ratio) +
                           ", 1/(1-gamma) = " + format_value(1 / (1 - g))),
        "F_disc and d_rho both come from tabular's discounted_occupancy"));
    // The Geo(1-gamma) mixture of horizon-averaged Fishers (fisher_information_horizon_averaged on
    // the model cut at each horizon k: the finite-horizon DP, no discounted occupancy), where
    // affordable (K^2/2 layers over nnz entries).
    if (nnz * K * K / 2 > 5e7) continue;
    Eigen::MatrixXd Fg = Eigen::MatrixXd::Zero(Fd.rows(), Fd.cols());
    double pk = 1 - g;  // P(H = k) = (1-gamma) gamma^{k-1}, k >= 1
    for (int k = 1; k <= K; ++k, pk *= g)
      Fg += pk * k * dense_fisher(tabular::fisher_information_horizon_averaged(pt.mdp.with_horizon(k), pol));
    const std::string geo = pt.where + "; K = " + std::to_string(K) + " horizons";
    if (!corrected_factor)  // the statement's first equality (the series is the Geo mixture)
      out.push_back(check_identity(
          label, "E[sum_h gamma^h psi psi^T] = E_{H~Geo(1-gamma) on {1,2,..}}[E[sum_{h<H} psi psi^T | H]]",
          (Fd - Fg).cwiseAbs().maxCoeff(), 0.0, 2 * tol, geo));
    // The last equality against the independent route: Geo mixture vs factor E_{d_rho}[psi psi^T].
    out.push_back(check_identity(
        label, stated + " against the Geo(1-gamma) mixture of finite-horizon Fishers",
        (Fg - factor * Fr).cwiseAbs().maxCoeff(), 0.0, 2 * tol * factor,
        geo + "; ||Geo mixture||_F / ||E_{d_rho}[psi psi^T]||_F = " + format_value(Fg.norm() / Fr.norm())));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks
