// `eq important sampling` (Section 2.1.2).
//   "g_i(tau_i^t | theta_i^{t-1}) is a biased estimator for grad V(theta_i^{t-1})", and
//   E_{tau ~ p(.|theta^t)}[omega(tau|theta^{t-1}, theta^t) g(tau|theta^{t-1})] = grad V(theta^{t-1}),
//   omega(tau|theta^{t-1}, theta^t) = p(tau|theta^{t-1})/p(tau|theta^t) = prod_h pi_{t-1}(a^h|s^h)/pi_t(a^h|s^h),
//   and (used by Lemma 2) E[omega] = 1, Var(omega) = E[(omega - 1)^2].
// Per pair (theta_old, theta_new), tau ~ p(.|theta_new):
//   - bias: ||E[g(.|theta_old)] - grad V(theta_old)||_2 > tolerance (an inequality from zero;
//     not applicable when theta_new = theta_old);
//   - E[omega g(.|theta_old)] = grad V(theta_old) (B4);
//   - E[omega] = 1 and Var(omega) = E[omega^2] - E[omega]^2 = E[(omega-1)^2].
// Routes: on models with <= 2e5 trajectories, enumeration (B6) of lib's reinforce_gradient and of
// the supplied log-weight (lib's log_importance_weight, or the swapped ratio of the negative
// control); otherwise the weighted moment DP (model_common.cpp) and the B7 moments of omega
// (tabular::importance_weight_moment), which follow the paper's definition and cannot take a
// corrupted weight. What it cannot show: anything about clipped weights (the released code's
// clipping is off in the analysed algorithm).
#include <algorithm>
#include <cmath>

#include "mdnpg/core/estimators.hpp"
#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::proofs_checks {
namespace {

double max_log_pi(const tabular::SoftmaxPolicy<double>& a, const tabular::SoftmaxPolicy<double>& b) {
  std::vector<double> la(static_cast<std::size_t>(a.num_actions())), lb(la.size());
  double m = 0;
  for (int s = 0; s < a.num_states(); ++s) {
    a.log_probabilities(s, la.data());
    b.log_probabilities(s, lb.data());
    for (std::size_t k = 0; k < la.size(); ++k) m = std::max({m, std::abs(la[k]), std::abs(lb[k])});
  }
  return m;
}

double bound_R(const tabular::TabularMdp& mdp) {
  const auto rr = mdp.reward_range();
  double s = 0, g = 1;
  for (int h = 0; h < mdp.horizon(); ++h, g *= mdp.gamma()) s += g;
  return std::max(std::abs(rr.min), std::abs(rr.max)) * s;
}

/// value > tolerance: an inequality from zero.
CheckResult nonzero(const std::string& label, const std::string& eq, double value, double tolerance,
                    const std::string& w) {
  CheckResult r = check_le(label, eq, tolerance, value, 0.0, w);
  // check_le reports Vacuous when value >= kVacuousFactor tolerance: for an inequality from zero a large
  // margin is the expected outcome, not a weak bound.
  if (r.verdict == Verdict::Vacuous || r.verdict == Verdict::Tight)
    r.verdict = value > tolerance ? Verdict::Holds : Verdict::Fails;
  if (!(value > tolerance)) r.verdict = Verdict::Fails;
  return r;
}

}  // namespace

LogWeight paper_log_weight() {
  return [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& o,
            const tabular::SoftmaxPolicy<double>& n) { return core::log_importance_weight(tau, o, n); };
}
LogWeight swapped_log_weight() {
  return [](const core::Trajectory& tau, const tabular::SoftmaxPolicy<double>& o,
            const tabular::SoftmaxPolicy<double>& n) { return core::log_importance_weight(tau, n, o); };
}

std::vector<CheckResult> check_important_sampling(const std::vector<ModelPair>& pairs, double b,
                                                  const LogWeight& log_omega) {
  const std::string label = "eq important sampling";
  std::vector<CheckResult> out;
  const double u = tol::kUnitRoundoff;
  for (const auto& pr : pairs) {
    const tabular::SoftmaxPolicy<double> po(pr.param, pr.theta_old), pn(pr.param, pr.theta_new);
    const int H = pr.mdp.horizon();
    const double nnz = static_cast<double>(pr.mdp.num_entries());
    const double Lmax = max_log_pi(po, pn);
    const double C = H * (bound_R(pr.mdp) + std::abs(b));
    // DP roundings: H layers of <= nnz + 8 terms, each weight exp(l_new) exp(l_old - l_new) with
    // relative error <= (2 + 2 Lmax) u.
    const double rel_dp = 8.0 * H * (nnz + 8) * (1 + Lmax) * u;
    const auto grad_old = tabular::policy_gradient(pr.mdp, po);
    const std::string w = pr.where + "; b = " + format_value(b);
    std::vector<double> Eg, Ewg;
    double M1 = 0, M2 = 0, Em1sq = 0, tol_vec = 0, tol_m1 = 0, tol_m2 = 0;
    if (tabular::trajectory_count_bound(pr.mdp) <= 200'000) {
      Eg.assign(grad_old.size(), 0.0);
      Ewg.assign(grad_old.size(), 0.0);
      std::vector<double> aEg(Eg.size(), 0.0), aEwg(Eg.size(), 0.0);
      double aM2 = 0;
      long long N = 0;
      tabular::for_each_trajectory(pr.mdp, pn, [&](const tabular::TrajectoryVisit& v) {
        const auto tau = to_trajectory(v);
        const double om = std::exp(log_omega(tau, po, pn));
        const auto g = core::reinforce_gradient(tau, po, pr.mdp.gamma(), b);
        ++N;
        M1 += v.probability * om;
        M2 += v.probability * om * om;
        aM2 += v.probability * om * om;
        Em1sq += v.probability * (om - 1) * (om - 1);
        for (std::size_t k = 0; k < g.size(); ++k) {
          Eg[k] += v.probability * g[k];
          aEg[k] += std::abs(v.probability * g[k]);
          Ewg[k] += v.probability * om * g[k];
          aEwg[k] += std::abs(v.probability * om * g[k]);
        }
      });
      // Summation of N terms, plus per term: p (2H roundings), omega (2H log differences of size
      // <= Lmax, then exp: relative 2H (1 + Lmax) u), g (H + 2).
      const auto m = static_cast<std::size_t>(N) + static_cast<std::size_t>((5 * H + 8) * (1 + Lmax));
      tol_vec = tol::sum_bound(m, std::max(*std::max_element(aEg.begin(), aEg.end()),
                                           *std::max_element(aEwg.begin(), aEwg.end()))) +
                rel_dp * C;
      tol_m1 = tol::sum_bound(m, std::max(M1, 1.0));
      tol_m2 = 4 * tol::sum_bound(m, std::max(aM2, 1.0));
      out.push_back(check_identity(label, "E_new[omega] = 1 (enumeration)", M1, 1.0, tol_m1,
                                   w + "; " + std::to_string(N) + " trajectories"));
      out.push_back(
          check_identity(label, "Var(omega) = E[(omega-1)^2] (enumeration): E[omega^2] - E[omega]^2 vs E[(omega-1)^2]",
                         M2 - M1 * M1, Em1sq, tol_m2, w));
    } else {
      Eg = weighted_score_return_mean(pr.mdp, pn, po, nullptr, b);
      Ewg = weighted_score_return_mean(pr.mdp, pn, po, &po, b);
      tol_vec = 2 * rel_dp * C;
      M1 = tabular::importance_weight_moment(pr.mdp, pn, po, 1.0);
      M2 = tabular::importance_weight_moment(pr.mdp, pn, po, 2.0);
      tol_m1 = rel_dp * std::max(M1, 1.0);
      tol_m2 = 4 * rel_dp * std::max(M2, 1.0);
      out.push_back(check_identity(label, "E_new[omega] = 1 (B7)", M1, 1.0, tol_m1, w));
      // With only the moments M1, M2 of B7, E[(omega-1)^2] = M2 - 2 M1 + 1.
      out.push_back(check_identity(label, "Var(omega) = E[(omega-1)^2] (B7): M2 - M1^2 vs M2 - 2 M1 + 1", M2 - M1 * M1,
                                   M2 - 2 * M1 + 1, tol_m2, w));
    }
    double bias2 = 0, res = 0;
    for (std::size_t k = 0; k < grad_old.size(); ++k) {
      bias2 += (Eg[k] - grad_old[k]) * (Eg[k] - grad_old[k]);
      res = std::max(res, std::abs(Ewg[k] - grad_old[k]));
    }
    out.push_back(check_identity(label, "E_new[omega g(.|theta_old)] = grad V(theta_old), max over coordinates", res,
                                 0.0, tol_vec, w));
    if (pr.theta_old == pr.theta_new) {
      out.push_back(not_applicable(
          label, "||E_new[g(.|theta_old)] - grad V(theta_old)|| > 0 (biased without the weight)", CheckKind::Identity,
          w + ": theta_new = theta_old, so the estimator is unbiased (no bias to detect)", 0, 0));
    } else {
      out.push_back(nonzero(label,
                            "||E_new[g(.|theta_old)] - grad V(theta_old)||_2 > tolerance (biased without the weight)",
                            std::sqrt(bias2), std::sqrt(static_cast<double>(grad_old.size())) * tol_vec, w));
    }
  }
  return out;
}

}  // namespace mdnpg::proofs_checks
