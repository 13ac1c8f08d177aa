// Assumption 2.5 (label `assumption 3`): "There exists a constant nu_i such that
//   Var(g_i(tau; theta)) = E||g_i(tau; theta) - grad V_i(theta)||^2 <= nu_i^2   (boundedVariance)
// for all policy pi_theta, where tau ~ p(.|theta). Define nubar^2 = (1/n) sum_i nu_i^2."
//
// Computed: the exact Var(g_i) by the REINFORCE moment DP (reinforce_moments,
// baseline b of the run) at every iterate theta_i^t with agent i's model; the valid global bound
// nu_i^2 = C_g^2 (Var <= E||g||^2 <= C_g^2, Lemma 1(ii)) per iterate and per probe theta (random
// search, entries up to +-1, 10, 100); the recomputed Var equals the run's recorded exact detail
// (identity, tolerance 8 H S A u E||g||^2: the DP sums H steps of S A terms of size E||g||^2, and
// Var = E||g||^2 - ||E g||^2 cancels). The witness of each probe reports the random-search max
// against the path-local nu_i^2 = max_t Var(g_i(.; theta_i^t)) (the value nubar2_path is built
// from): the path-local value is not a bound over all theta.
// What it can show: that nu_i^2 = C_g^2 is valid and how vacuous it is; the path and
// random-search values. What it cannot show: the exact sup over theta (not computable).
#include <cmath>
#include <limits>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

std::vector<CheckResult> check_assumption_3(const RunInstance& r, const PaperConstants& c, double C_g,
                                            const ProbeOptions& p) {
  std::vector<CheckResult> out;
  const double u = std::numeric_limits<double>::epsilon() / 2, Cg2 = C_g * C_g;
  const auto n = static_cast<Eigen::Index>(r.models.mdps.size());
  // Var = E||g||^2 - ||E g||^2 from the moment DP: chains of dp_chain roundings on terms up to
  // E||g||^2 <= C_g^2 (Lemma 1 (ii)), the difference's cancellation included: m = 2 dp_chain + 1.
  const double var_tol = rounding_tolerance(2 * dp_chain(r) + 1, Cg2);
  std::vector<double> path_max(static_cast<std::size_t>(n), 0.0);
  for (const auto& st : r.states) {
    double worst = -1;
    Eigen::Index wi = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& mdp = r.models.mdps[static_cast<std::size_t>(i)];
      const auto mom = tabular::reinforce_moments(mdp, policy(r, column(st.theta, i)), c.baseline);
      path_max[static_cast<std::size_t>(i)] = std::max(path_max[static_cast<std::size_t>(i)], mom.variance);
      if (mom.variance > worst) {
        worst = mom.variance;
        wi = i;
      }
      if (st.exact.agent.rows() == n) {
        const double tol =
            8.0 * mdp.horizon() * mdp.num_states() * mdp.num_actions() * u * std::max(1.0, mom.second_moment);
        // The run's record is tabular::reinforce_moments at the same theta and baseline: one
        // route, so a bookkeeping check (the records hold what the DP gives), not support.
        out.push_back(as_consistency(
            check_identity("assumption 3", "recomputed Var(g_i(.; theta_i^t)) = the run's recorded exact value",
                           mom.variance, st.exact.agent(i, 2), tol,
                           r.description + "; t = " + std::to_string(st.t) + ", agent " + std::to_string(i)),
            "both sides are tabular::reinforce_moments at theta_i^t with the run's baseline (the records call it)"));
      }
    }
    out.push_back(check_le("assumption 3", "path: max_i Var(g_i(.; theta_i^t)) <= nu_i^2 = C_g^2", worst, Cg2, var_tol,
                           r.description + "; t = " + std::to_string(st.t) + ", agent " + std::to_string(wi) +
                               ", C_g^2 = " + format_value(Cg2)));
  }
  const auto probes = probe_thetas(r.models.parametrization->num_params(), p);
  std::vector<double> rand_max(static_cast<std::size_t>(n), 0.0);
  std::vector<std::pair<double, Eigen::Index>> per_probe;
  for (const auto& th : probes) {
    double worst = -1;
    Eigen::Index wi = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double v =
          tabular::reinforce_moments(r.models.mdps[static_cast<std::size_t>(i)], policy(r, th), c.baseline).variance;
      rand_max[static_cast<std::size_t>(i)] = std::max(rand_max[static_cast<std::size_t>(i)], v);
      if (v > worst) {
        worst = v;
        wi = i;
      }
    }
    per_probe.emplace_back(worst, wi);
  }
  std::string cmp;
  for (Eigen::Index i = 0; i < n; ++i)
    cmp += (i ? "; " : "") + std::string("agent ") + std::to_string(i) + ": random-search max " +
           format_value(rand_max[static_cast<std::size_t>(i)]) + " vs path-local nu_i^2 " +
           format_value(path_max[static_cast<std::size_t>(i)]);
  for (std::size_t k = 0; k < probes.size(); ++k)
    out.push_back(check_le(
        "assumption 3", "random search: max_i Var(g_i(.; theta)) <= C_g^2", per_probe[k].first, Cg2, var_tol,
        r.description + "; probe theta #" + std::to_string(k) + " (seed " + std::to_string(p.seed) + "), agent " +
            std::to_string(per_probe[k].second) + ", C_g^2 = " + format_value(Cg2) + " [" + cmp + "]"));
  return out;
}

}  // namespace mdnpg::proofs_checks
