// The assumption group: Assumptions 2.1-2.6 (LaTeX labels `assumption 6`, `assumption 0`,
// `assumption 1`, `assumption 5`, `assumption 3`, `assumption 4`), Lemma 1 (`lemma 1`, parts
// (i) and (ii), Prop. 5.2 of Xu et al.) and Lemma 2 (Lemma 3 of Jiang et al., unlabelled in the
// paper: label `lemma 2`).
//
// Every check takes its inputs explicitly so that a test can pass a corrupted input or a wrong
// constant (the negative controls). The primitives below work on a model and parameters, so the
// RapidCheck properties can call them on random tiny models; the RunInstance versions apply them
// to the iterates of a run and to probe parameters drawn from `ProbeOptions`.
// One source file per statement: assumption_6.cpp, assumption_0.cpp, assumption_1.cpp,
// assumption_5.cpp, assumption_3.cpp, assumption_4.cpp, lemma_1_i.cpp, lemma_1_ii.cpp, lemma_2.cpp.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::proofs_checks {

/// Probe parameters besides the iterates: `per_scale` random theta (entries uniform in
/// [-scale, scale]) for each scale, from derive_seed(seed, ...).
/// {1, 10, 100}. A function defined out of line: GCC 12 reports a false -Wdangling-pointer for a
/// braced default member initializer copied where this struct is built inline.
std::vector<double> default_probe_scales();
struct ProbeOptions {
  std::uint64_t seed = 0;
  std::vector<double> scales = default_probe_scales();
  int per_scale = 3;
};
/// The probe thetas of `ProbeOptions` for dimension d (deterministic in the seed).
std::vector<std::vector<double>> probe_thetas(int d, const ProbeOptions& p);

// ---------------------------------------------------------------------------------------------
// `assumption 6` (Assumption 2.1) and the derived claim `def rho`.

/// W 1 = 1, 1^T W = 1^T (identities, tolerance n u per sum), W >= 0, W_ij > 0 only on an edge or
/// the diagonal (against `adjacency` when given (n x n, nonzero = edge); otherwise against W's own
/// support, which must then be symmetric: an undirected graph), and the claim rho = ||W - J/n||_2
/// in [0, 1) (condition rho <= 1 - 16 n u; NotApplicable when W is not doubly stochastic, since the
/// paper derives it from the assumption).
std::vector<CheckResult> check_assumption_6(const Eigen::MatrixXd& W, const std::string& description,
                                            const Eigen::MatrixXd* adjacency = nullptr);

// ---------------------------------------------------------------------------------------------
// `assumption 0` (Assumption 2.2): V bounded, and a bracket on V* (NOTATION.md B13).

/// max over non-stationary policies of V_H by backward DP: U_H = 0, U_h(s) = max_a [rbar(s,a) +
/// gamma sum_s' P(s'|s,a) U_{h+1}(s')], returns rho0^T U_0 (>= V(theta) for every theta).
double nonstationary_optimum(const tabular::TabularMdp& mdp);
/// V of a deterministic stationary policy (action[s]) by backward DP.
double deterministic_policy_value(const tabular::TabularMdp& mdp, const std::vector<int>& action);
/// max over deterministic stationary policies of (1/n) sum_i V_i (all A^S of them); NaN when
/// A^S > max_policies.
double best_deterministic_stationary(const std::vector<tabular::TabularMdp>& mdps, long long max_policies = 4096);
/// (1/n) sum_i V_i(theta).
double global_value(const std::vector<tabular::TabularMdp>& mdps, const tabular::SoftmaxParametrization& par,
                    const std::vector<double>& theta);

/// A bracket on V* = sup_theta V(theta) for a run, and on Delta = V* - V(thetabar^0).
struct DeltaBracket {
  double v_star_lower = 0;    ///< max of V over the run's iterates (copies and means) and, when A^S <= 4096, the best
                              ///< deterministic stationary policy
  double v_star_upper = 0;    ///< (1/n) sum_i of the non-stationary DP optimum of V_i, or (agents sharing one dynamics)
                              ///< the DP optimum of the averaged reward when smaller
  double delta_lower = 0;     ///< v_star_lower - V(thetabar^0)
  double delta_upper = 0;     ///< v_star_upper - V(thetabar^0)
  double value_at_mean0 = 0;  ///< V(thetabar^0)
  std::string lower_source;   ///< which candidate attained the lower bound
  std::string upper_source;   ///< which upper bound was used
};
DeltaBracket delta_bracket(const RunInstance& r);

/// |V(theta_i^t)| and |V(thetabar^t)| <= R (1 - gamma^H)/(1 - gamma) at every iterate (R, gamma,
/// H from `c`), and the bracket: lower <= upper (as Delta_lower <= Delta_upper), |upper| <= R (1 - gamma^H)/(1 -
/// gamma).
std::vector<CheckResult> check_assumption_0(const RunInstance& r, const PaperConstants& c);
/// The bracket part alone, from given numbers (so a test can corrupt one side).
/// `dp_operations`: the rounding chain of the DP values (dp_chain of the run).
std::vector<CheckResult> check_v_star_bracket(const DeltaBracket& b, double value_bound, const std::string& witness,
                                              double dp_operations);

// ---------------------------------------------------------------------------------------------
// `assumption 1` (Assumption 2.3): ||grad log pi(a|s)||^2 <= G and ||Hess log pi(a|s)||_2 <= M.

struct ScoreExtremes {
  double score_norm2 = 0;  ///< max_{s,a} ||psi(s,a)||^2
  double hess_norm = 0;    ///< max_s lambda_max(Phi_s (diag pi_s - pi_s pi_s^T) Phi_s^T)
  int score_state = -1, score_action = -1, hess_state = -1;
  int num_actions = 0, max_support = 0;  ///< A and max_s |I(s)| (the sizes behind the rounding allowance)
};
ScoreExtremes score_extremes(const tabular::SoftmaxPolicy<double>& policy);
/// Per iterate t (max over agents, states, actions) and per probe theta: score <= G, Hessian <= M.
std::vector<CheckResult> check_assumption_1(const RunInstance& r, const PaperConstants& c, const ProbeOptions& p);

// ---------------------------------------------------------------------------------------------
// `assumption 5` (Assumption 2.4): Var(omega(tau | theta~, theta)) <= W_omega, tau ~ p(.|theta).

/// Exact Var_{tau ~ p(.|theta)}(p(tau|theta~)/p(tau|theta)) = E[omega^2] - 1 (B7).
double omega_variance(const tabular::TabularMdp& mdp, const tabular::SoftmaxParametrization& par,
                      const std::vector<double>& theta_sampling, const std::vector<double>& theta_tilde);
/// log of a certified lower bound of E_{tau~p(.|theta_sampling)}[omega^2], omega = p(tau|theta_tilde)
/// / p(tau|theta_sampling), over `decisions` decisions: the trajectories that take action 0 at every
/// decision contribute at least c^decisions with c = min_x pi_tilde(0|x)^2 / pi_sampling(0|x)
/// (the transitions under action 0 sum to 1 over next states). A closed form from the two policy
/// tables, sharing nothing with importance_weight_moment's DP (`assumption 5`'s global part).
double log_omega_second_moment_lower_bound(const tabular::SoftmaxParametrization& par,
                                           const std::vector<double>& theta_sampling,
                                           const std::vector<double>& theta_tilde, int decisions);
/// Path: Var(omega(.|theta_i^t, theta_i^{t+1})) <= W (W = c.W_omega_path, the constant the other
/// checks use), per agent and t; global: the sequence theta = theta~ + s dir (dir lowers the logit
/// of action 0 in every state, s = 1, 2, 4, 8) has Var growing without bound, reported as a
/// failure of Var <= W with that witness.
std::vector<CheckResult> check_assumption_5(const RunInstance& r, const PaperConstants& c);

// ---------------------------------------------------------------------------------------------
// `assumption 3` (Assumption 2.5): Var(g_i(.; theta)) <= nu_i^2.

/// Var(g_i) at every iterate <= C_g^2 (`C_g` passed, so a test can pass a wrong one); the
/// recomputed Var equals the run's recorded one (identity); random-search Var <= C_g^2; and the
/// random-search max compared with the path-local nu_i^2 (max over the iterates).
std::vector<CheckResult> check_assumption_3(const RunInstance& r, const PaperConstants& c, double C_g,
                                            const ProbeOptions& p);

// ---------------------------------------------------------------------------------------------
// `assumption 4` (Assumption 2.6): F(theta) >= mu_F I.

/// lambda_min, lambda_max of the exact horizon-averaged Fisher of `def fim` (dense, symmetric eigen).
std::pair<double, double> fisher_eigen_range(const tabular::TabularMdp& mdp,
                                             const tabular::SoftmaxPolicy<double>& policy);
/// max_s ||F v_s|| / ||v_s|| over the per-(state, agent block) indicator vectors v_s (the null
/// vectors of the softmax Fisher: each block diag(pi) - pi pi^T annihilates 1).
double fisher_null_residual(const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& policy);
/// Per agent and t: undamped, lambda_min(F_i(theta_i^t)) >= mu (fails: F is singular, with the
/// null-vector identity as the proof); damped, lambda_min(F_i + eps I) >= mu (holds for mu = eps).
/// `mu` is the claimed mu_F (c.mu_F normally).
std::vector<CheckResult> check_assumption_4(const RunInstance& r, double mu, double eps);

// ---------------------------------------------------------------------------------------------
// `lemma 1` (i): ||Hess V||_2 <= L, and ||grad V(x) - grad V(x')|| <= L ||x - x'||.

/// ||Hess V(theta)||_2 for V = (1/n) sum_i V_i (exact value_hessian, symmetric eigen).
double value_hessian_norm(const std::vector<tabular::TabularMdp>& mdps, const tabular::SoftmaxParametrization& par,
                          const std::vector<double>& theta);
std::vector<CheckResult> check_lemma_1_i(const RunInstance& r, double L, const ProbeOptions& p);

// ---------------------------------------------------------------------------------------------
// `lemma 1` (ii): per trajectory ||g(tau; theta) - g(tau; theta~)|| <= L_g ||theta - theta~||, ||g|| <= C_g.

struct TrajectoryBounds {
  long long trajectories = 0;
  double max_g_norm = 0;  ///< max_tau max(||g(tau;theta)||, ||g(tau;theta~)||)
  double max_g_diff = 0;  ///< max_tau ||g(tau;theta) - g(tau;theta~)||
};
/// Over every trajectory of positive environment probability (enumeration under theta; softmax
/// policies give every action positive probability, so the set does not depend on theta).
TrajectoryBounds trajectory_bounds(const tabular::TabularMdp& mdp, const tabular::SoftmaxParametrization& par,
                                   const std::vector<double>& theta, const std::vector<double>& theta_tilde,
                                   double baseline, long long max_trajectories);
/// On models with at most `max_trajectories` trajectories (NotApplicable otherwise): pairs
/// (theta_i^t, theta_i^{t+1}), (theta_1^t, theta_n^t) and probe pairs, every agent's model.
std::vector<CheckResult> check_lemma_1_ii(const RunInstance& r, double L_g, double C_g, const ProbeOptions& p,
                                          long long max_trajectories = 200'000);

// ---------------------------------------------------------------------------------------------
// `lemma 2`: Var(omega) "=" C_omega^2 ||theta~ - theta||^2, C_omega^2 = H (2 H G + M)(W + 1).

/// max over the grid xi_k = theta + (k/grid) (theta~ - theta), k = 0..grid, of
/// Var_{tau ~ p(.|theta)}(omega(.|xi_k, theta)) (a grid max, not the exact segment sup).
double segment_omega_variance_max(const tabular::TabularMdp& mdp, const tabular::SoftmaxParametrization& par,
                                  const std::vector<double>& theta, const std::vector<double>& theta_tilde, int grid);
/// The pairs (theta, theta~) Lemma 2 is evaluated at, with the model of each: path pairs
/// (theta = theta_i^{t+1}, theta~ = theta_i^t, agent i's model) and random pairs at distances
/// `distances` from probe thetas.
struct Lemma2Pair {
  const tabular::TabularMdp* mdp = nullptr;
  std::vector<double> theta, theta_tilde;
  std::string name;
};
std::vector<Lemma2Pair> lemma_2_pairs(const RunInstance& r, const ProbeOptions& p,
                                      const std::vector<double>& distances);

/// (a) Var <= H (2HG + M)(1 + W_seg) ||Delta||^2 (the valid local form), (b) Var <= C_omega^2
/// ||Delta||^2 with the run's C_omega^2, at every pair of lemma_2_pairs. `w_seg_override` >= 0
/// replaces W_seg (negative control).
std::vector<CheckResult> check_lemma_2(const RunInstance& r, const PaperConstants& c, const ProbeOptions& p,
                                       const std::vector<double>& distances = {0.01, 0.1, 1.0, 3.0}, int grid = 32,
                                       double w_seg_override = -1);
/// `lemma 2: printed '='`: the paper's "=" read literally, Var = C_omega^2 ||Delta||^2, as ONE
/// finding about the text (not one failure per pair): the pair farthest from equality in units
/// of its tolerance, with the number of pairs where "=" fails in the witness. Holds when "="
/// holds at every pair (e.g. Delta = 0 alone); NotApplicable with no pair.
CheckResult lemma_2_printed_equality(const std::vector<Lemma2Pair>& pairs, const tabular::SoftmaxParametrization& par,
                                     double C_omega2, const std::string& description);

}  // namespace mdnpg::proofs_checks
