// `npg optimization` with `penalized KL`, and the range condition behind `eq: npgupdate`
// (Section 2.1.3).
//   penalized KL:     min_theta <-grad V, theta - theta^t> + (1/(2 eta)) KL(p(.|theta^t); p(.|theta));
//   npg optimization: min_theta <-grad V, theta - theta^t> + (1/(2 eta)) (theta - theta^t)^T F (theta - theta^t),
//   F = E[grad log p grad log p^T] (the trajectory FIM, = H F of `def fim`), "approximating KL by its
//   second order information"; eq: npgupdate: the minimiser is theta^t + eta F^+ grad V.
// As written, the two problems agree to second order iff KL(p_theta || p_{theta+delta}) ~ delta^T F delta.
// Computed per point, for a random unit direction u (from the seed) and delta = s u:
//   r_c(s) = KL(s) / (c s^2 u^T F u), KL exact (B9, tabular::trajectory_kl), for c = 1 (the paper's
//   quadratic) and c = 1/2 (the second-order Taylor term), at s = s0, 2 s0, 4 s0; the limit is
//   estimated by second-order Richardson, r** = (8 r(s) - 6 r(2s) + r(4s))/3 (removes the O(s) and
//   O(s^2) terms), and compared with 1. The tolerance is |r(s) - r(2s)| + |r* - r**| (the sizes of the
//   first- and second-order terms, r* = 2 r(s) - r(2s), which bound the O(s^3) remainder at this s)
//   plus 5 times the rounding of KL (relative 8 H A u (1 + max|log pi|) / KL).
// The base step s0 is the one of 1e-3, 1e-2, 1e-1 with the smallest tolerance: a near-deterministic
// policy has u^T F u ~ 1e-9, where KL(1e-2) ~ 1e-13 is at the rounding level of its terms and only a
// larger step resolves the limit; a strongly curved direction needs the smaller one.
// Power: the two constants differ by a factor 2, so r_1 is 1 under the paper's quadratic and 1/2
// under the Taylor term (r_{1/2}: 1 and 2). A point whose tolerance reaches half-way to the other
// constant's value (1/4 for c = 1, 1/2 for c = 1/2) cannot tell them apart: it is Inconclusive (it
// neither supports nor refutes either form), never "holds".
// Range condition: ||F F^+ grad V - grad V|| with F F^+ = U_r U_r^T from the SVD (singular values
// above d eps sigma_max), tolerance 16 d u ||grad V||. It holds for every softmax policy (grad V
// and range(F) both lie in span{psi(s,a): (s,a) reachable}), so its negative control is a gradient
// shifted by a null-space vector of F. What it cannot show: the quality of the quadratic model for
// finite steps (only its limit).
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {

FisherFn trajectory_fisher() {
  return [](const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& p) {
    return Eigen::MatrixXd(mdp.horizon() * dense_fisher(tabular::fisher_information_horizon_averaged(mdp, p)));
  };
}
FisherFn discounted_fisher() {
  return [](const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& p) {
    return dense_fisher(tabular::fisher_information_discounted(mdp, p));
  };
}

std::vector<CheckResult> check_npg_optimization(const std::vector<ModelPoint>& points, const FisherFn& fisher,
                                                std::uint64_t seed) {
  std::vector<CheckResult> out;
  const double u = tol::kUnitRoundoff;
  std::uint64_t idx = 0;
  for (const auto& pt : points) {
    const auto pol = pt.policy();
    const Eigen::MatrixXd F = fisher(pt.mdp, pol);
    Rng rng(derive_seed(seed, 5000 + idx++));
    Eigen::VectorXd dir(static_cast<Eigen::Index>(pt.theta.size()));
    for (auto& x : dir) x = rng.normal();
    dir.normalize();
    const double uFu = dir.dot(F * dir);
    const auto kl_at = [&](double s) {
      auto th = pt.theta;
      for (std::size_t k = 0; k < th.size(); ++k) th[k] += s * dir(static_cast<Eigen::Index>(k));
      return tabular::trajectory_kl(pt.mdp, pol, tabular::SoftmaxPolicy<double>(pt.param, th));
    };
    // Rounding of the exact KL: each term pi_p(a|s)(log pi_p - log pi_q) carries the rounding of the
    // log-probabilities, u (1 + max |log pi|), not of the difference: absolute 8 H A u (1 + Lmax) in
    // total (the weights d_h(s) pi(a|s) sum to H), relative to KL(s).
    double Lmax = 0;
    {
      std::vector<double> lp(static_cast<std::size_t>(pt.mdp.num_actions()));
      for (int st = 0; st < pt.mdp.num_states(); ++st) {
        pol.log_probabilities(st, lp.data());
        for (double x : lp) Lmax = std::max(Lmax, std::abs(x));
      }
    }
    const double H = pt.mdp.horizon(), A = pt.mdp.num_actions();
    const double kl_rounding = 8 * H * A * u * (1 + Lmax);
    // The Richardson estimate of r_c's limit from base step s0, with its tolerance.
    struct Limit {
      double s0, r1, r2, r4, estimate, tolerance;
    };
    const auto limit_at = [&](double s0, double c) {
      const double kl1 = kl_at(s0), kl2 = kl_at(2 * s0), kl4 = kl_at(4 * s0);
      const auto ratio = [&](double kl, double step) { return kl / (c * step * step * uFu); };
      Limit l{s0, ratio(kl1, s0), ratio(kl2, 2 * s0), ratio(kl4, 4 * s0), 0, 0};
      // r(s) = r0 + c1 s + c2 s^2 + O(s^3): first-order Richardson 2 r(s) - r(2s) removes c1,
      // second-order (8 r(s) - 6 r(2s) + r(4s))/3 removes c1 and c2.
      const double rstar = 2 * l.r1 - l.r2;
      l.estimate = (8 * l.r1 - 6 * l.r2 + l.r4) / 3;
      const double round_rel = kl_rounding / std::max(kl1, std::numeric_limits<double>::min());
      l.tolerance = std::abs(l.r1 - l.r2) + std::abs(rstar - l.estimate) + 5 * round_rel;
      if (!std::isfinite(l.tolerance)) l.tolerance = INFINITY;
      return l;
    };
    for (double c : {1.0, 0.5}) {
      Limit best = limit_at(1e-3, c);
      for (double s0 : {1e-2, 1e-1}) {
        const Limit l = limit_at(s0, c);
        if (l.tolerance < best.tolerance) best = l;
      }
      const std::string eq =
          c == 1.0 ? "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((s u)^T F (s u)) = 1 (the paper's quadratic)"
                   : "lim_{s->0} KL(p_theta || p_{theta+s u}) / ((1/2)(s u)^T F (s u)) = 1 (second-order Taylor)";
      std::string where = pt.where + "; u random unit (seed " + std::to_string(seed) + ", #" + std::to_string(idx - 1) +
                          "); base step s0 = " + format_value(best.s0) +
                          ", ratio at s0, 2 s0, 4 s0: " + format_value(best.r1) + ", " + format_value(best.r2) + ", " +
                          format_value(best.r4) + "; u^T F u = " + format_value(uFu);
      auto r = check_identity("npg optimization", eq, best.estimate, 1.0, best.tolerance, where);
      // Half the distance from 1 to the other constant's value of r_c (1/2 for c = 1, 2 for c = 1/2).
      const double half_way = 0.5 * std::abs(1.0 - (c == 1.0 ? 0.5 : 2.0));
      if (!(best.tolerance < half_way)) {
        r.verdict = Verdict::Inconclusive;
        r.witness += "; tolerance " + format_value(best.tolerance) + " >= " + format_value(half_way) +
                     " (half-way to the other constant): this point cannot tell the two quadratics apart";
      }
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::vector<CheckResult> check_npg_range(const std::vector<ModelPoint>& points,
                                         const std::function<Eigen::VectorXd(const ModelPoint&)>& gradient_shift) {
  std::vector<CheckResult> out;
  for (const auto& pt : points) {
    const auto pol = pt.policy();
    const Eigen::MatrixXd F = trajectory_fisher()(pt.mdp, pol);
    const auto gv = tabular::policy_gradient(pt.mdp, pol);
    Eigen::VectorXd g = Eigen::Map<const Eigen::VectorXd>(gv.data(), static_cast<Eigen::Index>(gv.size()));
    if (gradient_shift) g += gradient_shift(pt);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(F, Eigen::ComputeFullU);
    const auto& sv = svd.singularValues();
    const double d = static_cast<double>(F.rows());
    const double cut = d * std::numeric_limits<double>::epsilon() * (sv.size() ? sv(0) : 0.0);
    Eigen::Index rnk = 0;
    while (rnk < sv.size() && sv(rnk) > cut) ++rnk;
    const Eigen::MatrixXd Ur = svd.matrixU().leftCols(rnk);
    const double res = (Ur * (Ur.transpose() * g) - g).norm();
    out.push_back(check_identity(
        "eq: npgupdate", "||F F^+ grad V - grad V|| = 0 (grad V in range(F), so F^+ grad V minimises npg optimization)",
        res, 0.0, 16 * d * tol::kUnitRoundoff * std::max(g.norm(), 1e-300),
        pt.where + "; rank(F) = " + std::to_string(rnk) + " of " + std::to_string(F.rows()) +
            ", ||grad V|| = " + format_value(g.norm())));
  }
  return out;
}

}  // namespace mdnpg::proofs_checks
