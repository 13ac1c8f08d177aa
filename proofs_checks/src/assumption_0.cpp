// Assumption 2.2 (label `assumption 0`): "The objective function V(theta) is upper bounded, i.e.,
// V* := sup_theta V(theta) < +infinity."
//
// Computed: |V(theta)| <= R (1 - gamma^H)/(1 - gamma) at every iterate (each
// copy theta_i^t and the means thetabar^t; V = (1/n) sum_i V_i by the exact DP), which is the
// bound that makes V* finite, and a bracket on V*:
//   upper = (1/n) sum_i max_{non-stationary pi} V_i(pi)  (backward DP with max, below): valid
//           because sup_theta (1/n) sum_i V_i(theta) <= (1/n) sum_i sup_theta V_i(theta) and every
//           softmax policy is a (stationary) policy;
//   lower = the best V over the run's iterates, and the best deterministic stationary policy
//           (all A^S of them, when A^S <= 4096): a limit of softmax policies, so <= V*.
// When the agents share one dynamics (collaborative RL) the DP optimum of the averaged reward is
// used instead when smaller (B13 (S3)). Checks lower <= upper and |upper| <= R (1 - gamma^H)/(1 - gamma). The tolerance
// of each DP is a few H S A u |V|: rounding_tolerance(dp_operations + 2, bound), derived below. What it can show:
// V is bounded (trivially true for finite tabular MDPs) and how wide the bracket on V* (hence on Delta of the Theorem)
// is. What it cannot show: the exact V* (the sup over stationary softmax policies is not a DP quantity).
#include <cmath>

#include "assumption_common.hpp"
#include "mdnpg/proofs_checks/assumption_checks.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::proofs_checks {

using namespace assume_detail;

namespace {
/// Backward DP: U_h(s) = op_a [rbar(s,a) + gamma sum_s' P U_{h+1}(s')]; op = max, or the given action.
template <class Pick>
double backward_dp(const tabular::TabularMdp& mdp, Pick pick) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  std::vector<double> U(static_cast<std::size_t>(S), 0.0), next(static_cast<std::size_t>(S));
  std::vector<double> q(static_cast<std::size_t>(A));
  for (int h = mdp.horizon() - 1; h >= 0; --h) {
    for (int s = 0; s < S; ++s) {
      for (int a = 0; a < A; ++a) {
        double cont = 0;
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
          cont += mdp.probability(k) * U[static_cast<std::size_t>(mdp.next_state(k))];
        q[static_cast<std::size_t>(a)] = mdp.expected_reward(s, a) + mdp.gamma() * cont;
      }
      next[static_cast<std::size_t>(s)] = pick(s, q);
    }
    U.swap(next);
  }
  double v = 0;
  for (int s = 0; s < S; ++s)
    v += mdp.initial_distribution()[static_cast<std::size_t>(s)] * U[static_cast<std::size_t>(s)];
  return v;
}
}  // namespace

double nonstationary_optimum(const tabular::TabularMdp& mdp) {
  return backward_dp(mdp, [](int, const std::vector<double>& q) { return *std::max_element(q.begin(), q.end()); });
}

double deterministic_policy_value(const tabular::TabularMdp& mdp, const std::vector<int>& action) {
  return backward_dp(mdp, [&action](int s, const std::vector<double>& q) {
    return q[static_cast<std::size_t>(action[static_cast<std::size_t>(s)])];
  });
}

double best_deterministic_stationary(const std::vector<tabular::TabularMdp>& mdps, long long max_policies) {
  if (mdps.empty()) return NAN;
  const int S = mdps[0].num_states(), A = mdps[0].num_actions();
  long long count = 1;
  for (int s = 0; s < S; ++s) {
    count *= A;
    if (count > max_policies) return NAN;
  }
  std::vector<int> act(static_cast<std::size_t>(S), 0);
  double best = -INFINITY;
  for (long long k = 0; k < count; ++k) {
    double v = 0;
    for (const auto& m : mdps) v += deterministic_policy_value(m, act);
    best = std::max(best, v / static_cast<double>(mdps.size()));
    for (int s = 0; s < S; ++s) {  // mixed-radix increment
      if (++act[static_cast<std::size_t>(s)] < A) break;
      act[static_cast<std::size_t>(s)] = 0;
    }
  }
  return best;
}

double global_value(const std::vector<tabular::TabularMdp>& mdps, const tabular::SoftmaxParametrization& par,
                    const std::vector<double>& theta) {
  // A non-owning shared_ptr: the policy lives only inside this call.
  const std::shared_ptr<const tabular::SoftmaxParametrization> p(&par, [](const tabular::SoftmaxParametrization*) {});
  const tabular::SoftmaxPolicy<double> pol(p, theta);
  double v = 0;
  for (const auto& m : mdps) v += tabular::value(m, pol);
  return v / static_cast<double>(mdps.size());
}

DeltaBracket delta_bracket(const RunInstance& r) {
  DeltaBracket b;
  const auto& mdps = r.models.mdps;
  const auto& par = *r.models.parametrization;
  for (const auto& m : mdps) b.v_star_upper += nonstationary_optimum(m);
  b.v_star_upper /= static_cast<double>(mdps.size());
  b.upper_source = "(1/n) sum_i V_i^{*,nonstat}";
  // Agents sharing one dynamics (collaborative RL, NOTATION.md B13 (S3)): the DP optimum of the
  // averaged reward is a tighter valid upper bound (max of a mean <= mean of the maxes).
  bool shared = true;
  for (const auto& m : mdps)
    shared = shared && m.dynamics() == mdps[0].dynamics() &&
             m.initial_distribution() == mdps[0].initial_distribution() && m.gamma() == mdps[0].gamma() &&
             m.horizon() == mdps[0].horizon();
  if (shared && mdps.size() > 1) {
    std::vector<double> avg(mdps[0].entry_rewards().size(), 0.0);
    for (const auto& m : mdps)
      for (std::size_t k = 0; k < avg.size(); ++k) avg[k] += m.entry_rewards()[k] / static_cast<double>(mdps.size());
    const double v = nonstationary_optimum(mdps[0].with_rewards(avg, "averaged reward"));
    if (v < b.v_star_upper) {
      b.v_star_upper = v;
      b.upper_source = "non-stationary DP optimum of the averaged reward (shared dynamics)";
    }
  }
  b.value_at_mean0 = global_value(mdps, par, r.theta0);
  b.v_star_lower = b.value_at_mean0;
  b.lower_source = "V(thetabar^0)";
  const auto its = iterates(r);
  for (std::size_t t = 0; t < its.size(); ++t) {
    const Eigen::MatrixXd& X = *its[t];
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      const double v = global_value(mdps, par, column(X, i));
      if (v > b.v_star_lower) {
        b.v_star_lower = v;
        b.lower_source = "V(theta_" + std::to_string(i) + "^" + std::to_string(t) + ")";
      }
    }
    const Eigen::VectorXd mean = X.rowwise().mean();
    const double v = global_value(mdps, par, std::vector<double>(mean.data(), mean.data() + mean.size()));
    if (v > b.v_star_lower) {
      b.v_star_lower = v;
      b.lower_source = "V(thetabar^" + std::to_string(t) + ")";
    }
  }
  const double det = best_deterministic_stationary(mdps);
  if (std::isfinite(det) && det > b.v_star_lower) {
    b.v_star_lower = det;
    b.lower_source = "best deterministic stationary policy";
  }
  b.delta_lower = b.v_star_lower - b.value_at_mean0;
  b.delta_upper = b.v_star_upper - b.value_at_mean0;
  return b;
}

std::vector<CheckResult> check_v_star_bracket(const DeltaBracket& b, double value_bound, const std::string& witness,
                                              double dp_operations) {
  // Both ends are DP values (chains of dp_operations roundings, dp_chain) of magnitude <= value_bound,
  // less the same V(thetabar^0).
  const double tol = rounding_tolerance(dp_operations + 2, value_bound);
  std::vector<CheckResult> out;
  // As Delta_lower <= Delta_upper (both >= 0 when the bracket is right: the lower bound includes
  // V(thetabar^0)), so that the ratio is meaningful for negative values.
  out.push_back(check_le(
      "assumption 0",
      "V* bracket: lower (" + b.lower_source + ") <= upper (" + b.upper_source + "), as Delta_lower <= Delta_upper",
      b.delta_lower, b.delta_upper, tol,
      witness + "; V*_lower = " + format_value(b.v_star_lower) + ", V*_upper = " + format_value(b.v_star_upper) +
          ", Delta in [" + format_value(b.delta_lower) + ", " + format_value(b.delta_upper) + "]"));
  out.push_back(check_le("assumption 0", "|V*_upper| <= R (1 - gamma^H)/(1 - gamma)", std::abs(b.v_star_upper),
                         value_bound, tol, witness + "; V*_upper = " + format_value(b.v_star_upper)));
  return out;
}

std::vector<CheckResult> check_assumption_0(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double bound = c.gamma < 1 ? c.R * (1 - std::pow(c.gamma, c.H)) / (1 - c.gamma) : c.R * c.H;
  const double H_ops = 8;  // the bound: a pow (<= 1 ulp), a subtraction, a product and a division
  const auto& mdps = r.models.mdps;
  const auto& par = *r.models.parametrization;
  const auto its = iterates(r);
  for (std::size_t t = 0; t < its.size(); ++t) {
    const Eigen::MatrixXd& X = *its[t];
    double worst = 0;
    std::string where;
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      const double v = std::abs(global_value(mdps, par, column(X, i)));
      if (v >= worst) {
        worst = v;
        where = "theta_" + std::to_string(i) + "^" + std::to_string(t);
      }
    }
    const Eigen::VectorXd mean = X.rowwise().mean();
    const double vm = std::abs(global_value(mdps, par, std::vector<double>(mean.data(), mean.data() + mean.size())));
    if (vm >= worst) {
      worst = vm;
      where = "thetabar^" + std::to_string(t);
    }
    out.push_back(
        check_le("assumption 0", "|V(theta)| <= R (1 - gamma^H)/(1 - gamma) at the iterates", worst, bound,
                 rounding_tolerance(dp_chain(r) + static_cast<double>(mdps.size()) + H_ops,
                                    bound),  // mean of n DPs; the bound's H-term power
                 r.description + "; t = " + std::to_string(t) + ", max at " + where + ", R = " + format_value(c.R)));
  }
  const auto b = delta_bracket(r);
  for (auto& x : check_v_star_bracket(b, bound, r.description, dp_chain(r))) out.push_back(std::move(x));
  return out;
}

}  // namespace mdnpg::proofs_checks
