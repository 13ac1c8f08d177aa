// Lemma 2 (Lemma 3 of Jiang et al.; unlabelled in the paper, label `lemma 2` here, its equation is
// `variance of importance weight`): "Under Assumptions 2.3 and 2.4, one has
//   Var(omega(tau | theta~, theta)) = E_{tau ~ p(.|theta)}[(omega(tau|theta~, theta) - 1)^2]
//                                   = C_omega^2 ||theta~ - theta||^2,  C_omega^2 = H(2HG + M)(W + 1)."
//
// Computed: Var exactly (importance_weight_moment, log space). The derivation
// (Taylor expansion of f(xi) = E_theta[omega(.|xi, theta)^2] around xi = theta, where f = 1 and
// grad f = 0, with ||Hess f(xi)|| <= 2H(2HG + M) f(xi)) gives the valid local form
//   Var <= H(2HG + M)(1 + W_seg) ||Delta||^2,  W_seg = max over xi in [theta, theta~] of Var_theta(omega(.|xi, theta)),
// with W_seg here a GRID max over xi_k = theta + (k/32) Delta, k = 0..32 (not the exact sup; the
// endpoint k = 32 is included, so W_seg >= Var). Three results per pair: (a) the local form, (b)
// Var <= C_omega^2 ||Delta||^2 with the run's C_omega^2 (path-local W_omega), (c) the paper's "="
// as an identity (its ratio says how far from an equality it is). Pairs: the realised
// (theta = theta_i^{t+1}, theta~ = theta_i^t) of agent i, and random pairs at distances 0.01, 0.1,
// 1, 3 from probe thetas (random unit directions). Tolerance 8 H S A u (1 + Var): cancellation
// in E[omega^2] - 1.
// What it can show: whether the bound holds where evaluated with a segment-local W, and that "="
// is not an identity. What it cannot show: the exact segment sup (a grid max), or a global W
// (there is none: see `assumption 5`).
#include <cmath>
#include <limits>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

double segment_omega_variance_max(const tabular::TabularMdp& mdp, const tabular::SoftmaxParametrization& par,
                                  const std::vector<double>& theta, const std::vector<double>& theta_tilde, int grid) {
  double w = 0;
  std::vector<double> xi(theta.size());
  for (int k = 0; k <= grid; ++k) {
    const double a = static_cast<double>(k) / grid;
    for (std::size_t j = 0; j < xi.size(); ++j) xi[j] = theta[j] + a * (theta_tilde[j] - theta[j]);
    w = std::max(w, omega_variance(mdp, par, theta, xi));
  }
  return w;
}

std::vector<Lemma2Pair> lemma_2_pairs(const RunInstance& r, const ProbeOptions& p,
                                      const std::vector<double>& distances) {
  std::vector<Lemma2Pair> pairs;
  const auto& par = *r.models.parametrization;
  const auto its = iterates(r);
  for (std::size_t t = 0; t + 1 < its.size(); ++t)
    for (Eigen::Index i = 0; i < its[t]->cols(); ++i)
      pairs.push_back({&r.models.mdps[static_cast<std::size_t>(i)], column(*its[t + 1], i), column(*its[t], i),
                       "path pair theta = theta_" + std::to_string(i) + "^" + std::to_string(t + 1) +
                           ", theta~ = theta_" + std::to_string(i) + "^" + std::to_string(t) + ", agent " +
                           std::to_string(i)});
  const auto probes = probe_thetas(par.num_params(), p);
  for (std::size_t k = 0; k < probes.size(); ++k) {
    Rng rng(derive_seed(p.seed, 9000 + k));
    std::vector<double> dir(probes[k].size());
    for (auto& x : dir) x = rng.normal();
    const double nd = norm(dir);
    for (double dd : distances) {
      auto tt = probes[k];
      for (std::size_t j = 0; j < tt.size(); ++j) tt[j] += dd * dir[j] / nd;
      pairs.push_back({&r.models.mdps[k % r.models.mdps.size()], probes[k], tt,
                       "random pair: theta = probe #" + std::to_string(k) + " (seed " + std::to_string(p.seed) +
                           "), theta~ = theta + " + format_value(dd) + " u (u random unit, stream " +
                           std::to_string(9000 + k) + ")"});
    }
  }
  return pairs;
}

std::vector<CheckResult> check_lemma_2(const RunInstance& r, const PaperConstants& c, const ProbeOptions& p,
                                       const std::vector<double>& distances, int grid, double w_seg_override) {
  std::vector<CheckResult> out;
  const auto& par = *r.models.parametrization;
  const double K = c.H * (2 * c.H * c.G + c.M);
  for (const auto& q : lemma_2_pairs(r, p, distances)) {
    const auto& mdp = *q.mdp;
    const double var = omega_variance(mdp, par, q.theta, q.theta_tilde);
    const double d2 = std::pow(dist(q.theta, q.theta_tilde), 2);
    const double wseg =
        w_seg_override >= 0 ? w_seg_override : segment_omega_variance_max(mdp, par, q.theta, q.theta_tilde, grid);
    const double tol = omega_variance_tolerance(mdp, var);
    const std::string w =
        r.description + "; " + q.name + ", ||Delta||^2 = " + format_value(d2) + ", Var = " + format_value(var);
    out.push_back(check_le("lemma 2",
                           "Var(omega) <= H(2HG+M)(1 + W_seg) ||Delta||^2 (W_seg: grid max over the segment)", var,
                           K * (1 + wseg) * d2, tol,
                           w + ", W_seg = " + format_value(wseg) +
                               (w_seg_override >= 0 ? " (override)" : " (grid of " + std::to_string(grid + 1) + ")")));
    out.push_back(check_le("lemma 2", "Var(omega) <= C_omega^2 ||Delta||^2 (C_omega^2 with W_omega_path)", var,
                           c.C_omega2 * d2, tol, w + ", C_omega^2 = " + format_value(c.C_omega2)));
  }
  return out;
}

CheckResult lemma_2_printed_equality(const std::vector<Lemma2Pair>& pairs, const tabular::SoftmaxParametrization& par,
                                     double C_omega2, const std::string& description) {
  CheckResult worst;
  double worst_score = -1;
  int deviating = 0;
  for (const auto& q : pairs) {
    const double var = omega_variance(*q.mdp, par, q.theta, q.theta_tilde);
    const double d2 = std::pow(dist(q.theta, q.theta_tilde), 2);
    const double tol = omega_variance_tolerance(*q.mdp, var);
    auto e =
        check_identity("lemma 2: printed '='", "Var(omega) = C_omega^2 ||Delta||^2 (the paper's '=' read literally)",
                       var, C_omega2 * d2, tol,
                       description + "; " + q.name + ", ||Delta||^2 = " + format_value(d2) +
                           ", Var = " + format_value(var) + ", C_omega^2 = " + format_value(C_omega2));
    if (e.verdict == Verdict::Fails) ++deviating;
    const double score = std::abs(e.lhs - e.rhs) / e.tolerance;
    if (score > worst_score || std::isnan(score)) {
      worst_score = score;
      worst = e;
    }
  }
  if (pairs.empty())
    return not_applicable("lemma 2: printed '='", "Var(omega) = C_omega^2 ||Delta||^2", CheckKind::Identity,
                          description + "; no pair to evaluate");
  worst.witness += "; the '=' fails at " + std::to_string(deviating) + " of " + std::to_string(pairs.size()) +
                   " pairs (one finding about the text: the derivation gives '<=', which `lemma 2` checks)";
  return worst;
}

}  // namespace mdnpg::proofs_checks
