// Lemma `lemma jiang2021` (Lemma 8 of Jiang et al., eqs `eq v1`, `eq v2`):
//   eq v1: sum_{t=0}^T E||vbar^t - gradbar V(theta^t)||^2 <= nubar^2/(n beta B) + 2 beta nubar^2 T/n
//          + 12 Phi^2 eta^2/(n beta) sum_{t<T} E||dbar^t||^2 + 24 Phi^2/(beta n^2) sum_{t<=T} E||theta^t - ..||^2;
//   eq v2: sum_{t=0}^T E||v^t - gradtilde V(theta^t)||^2 <= n nubar^2/(beta B) + 2 n beta T nubar^2
//          + 12 n eta^2 Phi^2/beta sum_{t<T} E||dbar^t||^2 + 24 Phi^2/beta sum_{t<=T} E||theta^t - ..||^2.
// [MC] on an ensemble (paired per-run sums), no step-size condition in the lemma.
// The recursion it rests on (derived here): with e_i^t = v_i^t - grad V_i(theta_i^t), given F_t the
// v_i^{t+1} are independent across agents with E[v_i^{t+1} | F_t] = grad V_i(theta_i^{t+1}) + (1-beta) e_i^t
// (unbiased importance weighting), and grad V_i(theta_i^{t+1}), e^t are F_t-measurable, so
//   E[||ebar^{t+1}||^2 | F_t] = (1-beta)^2 ||ebar^t||^2 + (1/n^2) sum_i tr Cov(v_i^{t+1} | F_t)   [ID]
// with no cross term (ebar^t depends on theta^t and v^t only, both F_t-measurable; the innovation
// z_i = v_i^{t+1} - E[v_i^{t+1} | F_t] has conditional mean 0). The inequality form
//   <= (1-beta)^2 ||ebar^t||^2 + 2 beta^2 nubar^2/n + 4 Phi^2/n^2 ||theta^{t+1} - theta^t||^2   [COND]
// follows from tr Cov(z_i) <= 2 beta^2 Var(g_i) + 2 (1-beta)^2 E||g_new - omega g_old||^2 <= 2 beta^2 nu_i^2 + 4 Phi^2
// ||dtheta_i||^2. The identity is also checked by joint enumeration of every agent's tau^{t+1} on tiny models
// (enumerated_next_mean_error), where a swapped importance ratio must break it.
#include <cmath>
#include <functional>
#include <stdexcept>

#include "mdnpg/core/conditional_moments.hpp"
#include "mdnpg/core/estimators.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "path_internal.hpp"

namespace mdnpg::proofs_checks {
using namespace path_detail;

namespace {
/// The tolerance of `lemma jiang2021: recursion` and its bound, on d parameters and horizon H:
/// E[v | F_t] - grad V_i(theta_i^{t+1}) is a difference of DP sums of size `scale`, each with
/// O(d H) rounded operations: error eps = 64 d H u scale per entry, on the squared norm
/// 2 sqrt(|lhs|) eps sqrt(d) + d eps^2; the trace covariances and the bound's terms are DP sums
/// of the same O(d H) operations on their own size: rounding_tolerance(32 d H, |lhs| + |rhs|).
double recursion_tolerance(double lhs, double rhs, double scale, double d, double H) {
  const double eps = 64.0 * d * H * kU * scale;
  return 2 * std::sqrt(std::abs(lhs)) * eps * std::sqrt(d) + d * eps * eps +
         rounding_tolerance(32 * d * H, std::abs(lhs) + std::abs(rhs));
}

std::vector<double> col(const Eigen::MatrixXd& X, Eigen::Index i) {
  return std::vector<double>(X.col(i).data(), X.col(i).data() + X.rows());
}
tabular::SoftmaxPolicy<double> policy(const core::AgentModels& m, const Eigen::MatrixXd& X, Eigen::Index i) {
  return tabular::SoftmaxPolicy<double>(m.parametrization, col(X, i));
}
Eigen::VectorXd grad(const core::AgentModels& m, const Eigen::MatrixXd& X, Eigen::Index i) {
  const auto g = tabular::policy_gradient(m.mdps[static_cast<std::size_t>(i)], policy(m, X, i));
  return Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
}
Eigen::VectorXd mean_error(const core::AgentModels& m, const Eigen::MatrixXd& theta, const Eigen::MatrixXd& v) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(v.rows());
  for (Eigen::Index i = 0; i < v.cols(); ++i) e += v.col(i) - grad(m, theta, i);
  return e / static_cast<double>(v.cols());
}

struct StepMoments {
  double lhs = 0;        // E[||ebar^{t+1}||^2 | F_t] from the exact conditional means and tr Cov
  double sum_trcov = 0;  // sum_i tr Cov(v_i^{t+1} | F_t)
  double scale = 0;      // size of the terms (for the tolerance)
};
StepMoments step_moments(const core::AgentModels& m, const Eigen::MatrixXd& theta_t, const Eigen::MatrixXd& theta_next,
                         const Eigen::MatrixXd& v_t, double beta, double baseline) {
  const auto n = v_t.cols();
  Eigen::VectorXd mbar = Eigen::VectorXd::Zero(v_t.rows());
  StepMoments s;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto mm = core::momentum_conditional_moments(m.mdps[static_cast<std::size_t>(i)], policy(m, theta_t, i),
                                                       policy(m, theta_next, i), col(v_t, i), beta, baseline);
    const Eigen::Map<const Eigen::VectorXd> mean(mm.mean.data(), static_cast<Eigen::Index>(mm.mean.size()));
    const Eigen::VectorXd g = grad(m, theta_next, i);
    mbar += mean - g;
    s.sum_trcov += mm.trace_covariance;
    s.scale = std::max(s.scale, mean.norm() + g.norm());
  }
  mbar /= static_cast<double>(n);
  s.lhs = mbar.squaredNorm() + s.sum_trcov / static_cast<double>(n * n);
  return s;
}
}  // namespace

double recursion_identity_rhs(const core::AgentModels& m, const Eigen::MatrixXd& theta_t,
                              const Eigen::MatrixXd& theta_next, const Eigen::MatrixXd& v_t, double beta,
                              double baseline) {
  const auto s = step_moments(m, theta_t, theta_next, v_t, beta, baseline);
  const double n = static_cast<double>(v_t.cols());
  return (1 - beta) * (1 - beta) * mean_error(m, theta_t, v_t).squaredNorm() + s.sum_trcov / (n * n);
}

double enumerated_next_mean_error(const core::AgentModels& m, const Eigen::MatrixXd& theta_t,
                                  const Eigen::MatrixXd& theta_next, const Eigen::MatrixXd& v_t, double beta,
                                  double baseline, ImportanceRatio ratio) {
  const auto n = v_t.cols();
  // Per agent: every tau^{t+1} ~ p_i(.|theta_i^{t+1}) with its probability and e_i^{t+1}(tau).
  std::vector<std::vector<std::pair<double, Eigen::VectorXd>>> per_agent(static_cast<std::size_t>(n));
  double product = 1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& mdp = m.mdps[static_cast<std::size_t>(i)];
    const auto old_p = policy(m, theta_t, i), new_p = policy(m, theta_next, i);
    const Eigen::VectorXd g_next = grad(m, theta_next, i);
    const auto vprev = col(v_t, i);
    tabular::for_each_trajectory(mdp, new_p, [&](const tabular::TrajectoryVisit& tv) {
      core::Trajectory tau;
      tau.states.assign(tv.states.begin(), tv.states.end());
      tau.actions.assign(tv.actions.begin(), tv.actions.end());
      tau.rewards.assign(tv.rewards.begin(), tv.rewards.end());
      std::vector<double> v;
      if (ratio == ImportanceRatio::Paper) {
        v = core::momentum_estimate(tau, vprev, old_p, new_p, mdp.gamma(), baseline, beta);
      } else {
        const auto gn = core::reinforce_gradient(tau, new_p, mdp.gamma(), baseline);
        const auto go = core::reinforce_gradient(tau, old_p, mdp.gamma(), baseline);
        const double w = std::exp(-core::log_importance_weight(tau, old_p, new_p));  // p_new/p_old: swapped
        v.resize(gn.size());
        for (std::size_t j = 0; j < gn.size(); ++j) v[j] = beta * gn[j] + (1 - beta) * (vprev[j] + gn[j] - w * go[j]);
      }
      const Eigen::Map<const Eigen::VectorXd> vv(v.data(), static_cast<Eigen::Index>(v.size()));
      per_agent[static_cast<std::size_t>(i)].emplace_back(tv.probability, vv - g_next);
    });
    product *= static_cast<double>(per_agent[static_cast<std::size_t>(i)].size());
  }
  if (product > 2e7)
    throw std::invalid_argument("enumerated_next_mean_error: joint enumeration too large (" + format_general(product) +
                                ")");
  // Joint enumeration over the product of the agents' trajectories (no independence shortcut).
  double total = 0;
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(v_t.rows());
  std::function<void(Eigen::Index, double)> rec = [&](Eigen::Index i, double p) {
    if (i == n) {
      total += p * (acc / static_cast<double>(n)).squaredNorm();
      return;
    }
    for (const auto& [pi, e] : per_agent[static_cast<std::size_t>(i)]) {
      acc += e;
      rec(i + 1, p * pi);
      acc -= e;
    }
  };
  rec(0, 1.0);
  return total;
}

std::vector<CheckResult> check_v_recursion_identity(const RunInstance& r) {
  std::vector<CheckResult> out;
  const double beta = r.options.momentum, n = static_cast<double>(r.W.rows());
  const double d = static_cast<double>(r.states.at(0).theta.rows()), H = r.models.mdps.at(0).horizon();
  for (std::size_t k = 0; k + 1 < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const auto s = step_moments(r.models, st.theta, r.states[k + 1].theta, st.v, beta, r.options.baseline);
    const Eigen::VectorXd ebar = st.v.rowwise().mean() - st.exact.grad_local.rowwise().mean();
    const double rhs = (1 - beta) * (1 - beta) * ebar.squaredNorm() + st.exact.agent.col(4).sum() / (n * n);
    // recursion_tolerance: the DP sums' rounding, derived above.
    const double tol = recursion_tolerance(s.lhs, rhs, s.scale, d, H);
    out.push_back(
        check_identity("lemma jiang2021: recursion",
                       "E[||ebar^{t+1}||^2 | F_t] = (1-beta)^2 ||ebar^t||^2 + (1/n^2) sum_i tr Cov(v_i^{t+1} | F_t)",
                       s.lhs, rhs, tol, at(r, st.t)));
  }
  return out;
}

std::vector<CheckResult> check_v_recursion_bound(const RunInstance& r, const PaperConstants& c) {
  std::vector<CheckResult> out;
  const double beta = r.options.momentum, n = c.n;
  const double d = static_cast<double>(r.states.at(0).theta.rows()), H = r.models.mdps.at(0).horizon();
  for (std::size_t k = 0; k + 1 < r.states.size(); ++k) {
    const auto& st = r.states[k];
    const auto s = step_moments(r.models, st.theta, r.states[k + 1].theta, st.v, beta, r.options.baseline);
    const Eigen::VectorXd ebar = st.v.rowwise().mean() - st.exact.grad_local.rowwise().mean();
    const double step2 = (r.states[k + 1].theta - st.theta).squaredNorm();
    const std::pair<const char*, double> choices[] = {
        {"nubar^2 = mean_i Var(g_i(theta_i^{t+1}))", r.states[k + 1].exact.agent.col(2).mean()},
        {"nubar^2 = nubar2_path", c.nubar2_path}};
    for (const auto& [name, nu2] : choices) {
      const double rhs =
          (1 - beta) * (1 - beta) * ebar.squaredNorm() + 2 * beta * beta * nu2 / n + 4 * c.Phi2 / (n * n) * step2;
      out.push_back(conditional(check_le("lemma jiang2021: recursion bound",
                                         std::string("E[||ebar^{t+1}||^2 | F_t] <= (1-beta)^2 ||ebar^t||^2 + 2 beta^2 "
                                                     "nubar^2/n + 4 Phi^2/n^2 ||theta^{t+1} - theta^t||^2, ") +
                                             name,
                                         s.lhs, rhs, recursion_tolerance(s.lhs, rhs, s.scale, d, H),
                                         at(r, st.t) + ", " + name + " = " + format_general(nu2))));
    }
  }
  return out;
}

namespace {
template <class Rhs>
std::vector<CheckResult> v_mc(const Ensemble& e, const PaperConstants& c, const std::string& label,
                              const std::string& eq, bool stacked, Rhs rhs_f) {
  std::vector<CheckResult> out;
  const double beta = e.runs.at(0).options.momentum;
  if (!(beta > 0))
    return {not_applicable(label, eq, CheckKind::MonteCarloInequality,
                           e.description + ": beta = 0 (the bound divides by beta)")};
  const std::pair<const char*, double> choices[] = {{"nubar^2 = ensemble path max", c.nubar2_path},
                                                    {"nubar^2 = C_g^2", c.nubar2_Cg}};
  for (const auto& [name, nu2] : choices) {
    std::vector<double> lhs, rhs;
    for (const auto& r : e.runs) {
      double l = 0, sdbar = 0, sx = 0;
      for (std::size_t k = 0; k < r.states.size(); ++k) {
        const auto& st = r.states[k];
        l += stacked ? (st.v - st.exact.grad_local).squaredNorm()
                     : (st.v.rowwise().mean() - st.exact.grad_local.rowwise().mean()).squaredNorm();
        if (k + 1 < r.states.size()) sdbar += st.d.rowwise().mean().squaredNorm();
        sx += core::consensus_error(st.theta);
      }
      lhs.push_back(l);
      rhs.push_back(rhs_f(r, nu2, sdbar, sx));
    }
    auto res = check_mean_le(
        label, eq + ", " + name, lhs, rhs,
        e.description + ", " + name + " = " + format_general(nu2) + ", Phi^2 = " + format_general(c.Phi2));
    res.kind = CheckKind::MonteCarloInequality;
    out.push_back(res);
  }
  return out;
}
}  // namespace

std::vector<CheckResult> check_v1(const Ensemble& e, const PaperConstants& c) {
  return v_mc(e, c, "eq v1",
              "sum_{t<=T} E||vbar^t - gradbar V(theta^t)||^2 <= nubar^2/(n beta B) + 2 beta nubar^2 T/n + 12 Phi^2 "
              "eta^2/(n beta) sum_{t<T} E||dbar^t||^2 + 24 Phi^2/(beta n^2) sum_{t<=T} E||theta^t - ..||^2",
              false, [&](const RunInstance& r, double nu2, double sdbar, double sx) {
                const double b = r.options.momentum, n = c.n, B = r.options.batch_size, T = r.options.iterations,
                             eta = r.options.step_size;
                return nu2 / (n * b * B) + 2 * b * nu2 * T / n + 12 * c.Phi2 * eta * eta / (n * b) * sdbar +
                       24 * c.Phi2 / (b * n * n) * sx;
              });
}

std::vector<CheckResult> check_v2(const Ensemble& e, const PaperConstants& c) {
  return v_mc(e, c, "eq v2",
              "sum_{t<=T} E||v^t - gradtilde V(theta^t)||^2 <= n nubar^2/(beta B) + 2 n beta T nubar^2 + 12 n eta^2 "
              "Phi^2/beta sum_{t<T} E||dbar^t||^2 + 24 Phi^2/beta sum_{t<=T} E||theta^t - ..||^2",
              true, [&](const RunInstance& r, double nu2, double sdbar, double sx) {
                const double b = r.options.momentum, n = c.n, B = r.options.batch_size, T = r.options.iterations,
                             eta = r.options.step_size;
                return n * nu2 / (b * B) + 2 * n * b * T * nu2 + 12 * n * eta * eta * c.Phi2 / b * sdbar +
                       24 * c.Phi2 / b * sx;
              });
}

}  // namespace mdnpg::proofs_checks
