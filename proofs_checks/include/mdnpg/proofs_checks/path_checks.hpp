// The path group: Lemma `lemma tracking` (eqs `eq Y1`, `eq Y2`, `fact 1`,
// `eq Y3`, `diff theta`, `Error Y`), Lemma 6 of Xin (`lemma6a`, `lemma6b`), Lemmas
// `accumulated Error Y` (eq `error accumulated Y`) and `accumulatedErrorX`, and Lemma 8 of Jiang
// (`eq v1`, `eq v2`) with the exact conditional recursion it rests on.
//
// Stored convention (the index convention of NOTATION.md): states[k] holds theta^k, v^k, y^{k+1}, d^k; the paper's
// statements about step t -> t+1 are evaluated with k = the paper's t (or t - 1 where the paper
// bounds y^{t+1} by time-(t-1) quantities). Every check takes its inputs explicitly, so a test can
// pass a corrupted instance or an understated constant as a negative control.
#pragma once

#include <string>
#include <vector>

#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/proofs_checks/suite.hpp"

namespace mdnpg::proofs_checks {

/// theta^{k+1} (states[k+1].theta, or theta_final for the last state).
const Eigen::MatrixXd& path_next_theta(const RunInstance& r, std::size_t k);

/// `eq Y2` [PATH], every t = 0..T (y^0 = 0, v^{-1} = 0):
/// ||y^{t+1} - 1 ybar^{t+1}||^2 <= (1+rho^2)/2 ||y^t - ..||^2 + (1+rho^2) rho^2/(1-rho^2) ||v^t - v^{t-1}||^2.
std::vector<CheckResult> check_y2(const RunInstance& r, const PaperConstants& c);

/// The proof of Lemma `lemma tracking` step by step (src/lemma_tracking_steps.cpp): one result per
/// printed step (and t), labelled "eq Y1: step ...", "eq Y2: step ...", "diff theta: step ...",
/// and the steps on constants "eq Y3: step rho < 1", "Error Y: step algebra", "Error Y: step
/// coefficient" (Structural: they check the printed arithmetic); `eq Y1`, `eq Y2`, `diff theta`, `eq Y3`, `Error Y` are
/// the composed statements.
std::vector<CheckResult> check_tracking_steps(const RunInstance& r, const PaperConstants& c);
/// The step labels, in the proof's order.
std::vector<ProofStep> tracking_step_labels();
/// The steps on constants of the proofs of Lemmas `accumulated Error Y` and `accumulatedErrorX`
/// (src/accumulated_error_steps.cpp), one Condition result per step (and eta) and run.
std::vector<CheckResult> check_accumulated_error_steps(const RunInstance& r, const PaperConstants& c);
std::vector<std::string> accumulated_error_step_labels();
/// Why a tracking step cannot fail (it is then Structural evidence), "" for the others.
std::string tracking_step_structural(const std::string& label);

/// `diff theta` [PATH], t = 1..T+1: ||theta^t - theta^{t-1}||^2 <= 9 ||theta^{t-1} - ..||^2
/// + 12 eta^2 rho^2/mu_F^2 ||y^t - ..||^2 + 6 G^2 eta^2/mu_F^2 ||d^{t-1}||^2.
std::vector<CheckResult> check_diff_theta(const RunInstance& r, const PaperConstants& c);

/// The exact E||y^1 - 1 ybar^1||^2 by B12: ||((W-J/n)(x)I) m||^2 + sum_i D_ii Var(g_i(theta^0))/B.
double exact_initial_tracking_error(const RunInstance& r);
/// `eq Y1` [COND] at t = 0: exact value vs n rho^2 nubar^2/B + rho^2 sum_i ||grad V_i(thetabar^0)||^2
/// with nubar^2 = mean_i Var(g_i(theta^0)) (tightest valid at t = 0), nubar2_path and C_g^2.
std::vector<CheckResult> check_y1(const RunInstance& r, const PaperConstants& c);

/// The coefficient of `fact 1`: 8(1-beta)^2 L_g^2 + 8(1-beta)^2 C_g^2 C_omega^2 + 4 beta^2 L_g^2.
double fact1_coefficient(const PaperConstants& c, double beta);
/// `fact 1` [COND] per step k = 0..T: E[||v^{k+1} - v^k||^2 | F_k] (exact, agent column 5) <=
/// coef ||theta^{k+1} - theta^k||^2 + 4 n beta^2 nubar^2 + 4 beta^2 sum_i ||grad V_i(theta_i^k) - v_i^k||^2,
/// with nubar^2 = nubar2_path and = C_g^2 (two results per step).
std::vector<CheckResult> check_fact1(const RunInstance& r, const PaperConstants& c);
/// `fact 1: coefficient <= 12 Phi^2` [ARITH], max over beta in [0, 1] (the coefficient is a convex
/// quadratic in beta, so the max is at an endpoint) and at the run's beta.
std::vector<CheckResult> check_fact1_coefficient(const PaperConstants& c, double beta);

/// `fact 1: gradient step with L_g` [PATH], informative: the step of (61) of Jiang that bounds
/// ||grad V_i(theta_i^{t+1}) - grad V_i(theta_i^t)|| by L_g ||theta_i^{t+1} - theta_i^t|| (per agent, t < T).
std::vector<CheckResult> check_fact1_gradient_lipschitz(const RunInstance& r, const PaperConstants& c);

/// Constants of an ensemble for the [MC] statements: the same for every run (an expectation
/// bound has fixed constants): W_omega, nubar^2 path maxima over all runs of the ensemble.
PaperConstants ensemble_constants(const Ensemble& e);
/// `fact 1: unconditional` [MC]: per-run sums over t of both sides (two nubar^2 choices).
std::vector<CheckResult> check_fact1_mc(const Ensemble& e, const PaperConstants& c);

/// `eq Y3` [COND] (no step-size condition), k = 0..T: E[||y^{k+2} - ..||^2 | F_k] <=
/// (1+rho^2)/2 ||y^{k+1} - ..||^2 + 8 n beta^2 nubar^2/(1-rho^2) + 24 Phi^2/(1-rho^2) ||theta^{k+1} - theta^k||^2
/// + 8 beta^2/(1-rho^2) sum_i ||grad V_i(theta_i^k) - v_i^k||^2.
std::vector<CheckResult> check_y3(const RunInstance& r, const PaperConstants& c);
/// The step-size condition of Lemma `lemma tracking` (and `accumulated Error Y`):
/// eta <= mu_F (1-rho^2)/(24 sqrt2 Phi) [ARITH].
CheckResult check_error_y_condition(const RunInstance& r, const PaperConstants& c,
                                    const std::string& label = "Error Y: step-size condition");
/// `Error Y` [COND], k = 0..T (the paper's t = k + 1 >= 1): NotApplicable (one result) when the
/// step-size condition fails, unless `outside_condition` is set, in which case the bound is
/// evaluated anyway under the label `Error Y: outside condition` (informative).
std::vector<CheckResult> check_error_y(const RunInstance& r, const PaperConstants& c, bool outside_condition = false);

/// A nonnegative sequence triple with the constants of Lemma `lemma6Xin`.
struct Lemma6Sequences {
  std::vector<double> a, b, c;  ///< a_0..a_N, b_0..b_N, c_0..c_N
  double q = 0.5;               ///< the lemma's gamma in (0, 1)
  double d = 0;                 ///< the constant d (the paper asks d > 0; d = 0 is its limit)
  /// The relative rounding the data carry in the premise (its derivation beside the sequences'
  /// builder): the default is that of the premise's own four operations on exact data,
  /// rounding_tolerance(4, 1) = 8 u (the equality sequences are fl(q a + q b + c + d)). It is the
  /// premise's allowance, and the conclusion's tolerance gains premise_rounding/(1-q) on its sums
  /// (a slack of e_t in each premise step adds sum_t e_t/(1-q) to the conclusion).
  double premise_rounding = rounding_tolerance(4, 1.0);
  std::string description;
};
/// Premise of `lemma6a` on t = 1..N: a_t <= q a_{t-1} + q b_{t-1} + c_t + d, q in (0,1), all >= 0.
bool lemma6a_premise(const Lemma6Sequences& s, double rel_tol, std::string* why = nullptr);
/// Premise of `lemma6b`: a_{t+1} <= q a_t + b_{t-1} + d for t = 1..N-1.
bool lemma6b_premise(const Lemma6Sequences& s, double rel_tol, std::string* why = nullptr);
/// `lemma6a` conclusion for every T = 1..N [PATH]. With `require_premise`, one NotApplicable
/// result when the premise fails (the statement as stated); without it, the conclusion is
/// evaluated regardless (negative controls).
std::vector<CheckResult> check_lemma6a(const Lemma6Sequences& s, bool require_premise = true);
/// `lemma6b` conclusion for every T = 2..N.
std::vector<CheckResult> check_lemma6b(const Lemma6Sequences& s, bool require_premise = true);
/// Sequences built with equality (worst case): a_t = q a_{t-1} + q b_{t-1} + c_t + d (6a form)
/// or a_{t+1} = q a_t + b_{t-1} + d (6b form, with a_0 arbitrary).
Lemma6Sequences lemma6_equality_sequences(std::vector<double> b, std::vector<double> c, double a0, double a1, double q,
                                          double d, bool form_b);
/// Lemma 6 applied to a run's recorded sequences (a_t = ||theta^t - 1 thetabar^t||^2 with the
/// b, c of the proof of `accumulatedErrorX` from eqErrorX; 6b with the shifted b). Labels lemma6a / lemma6b.
std::vector<CheckResult> check_lemma6_on_run(const RunInstance& r, const PaperConstants& c, bool form_b);

/// A_1 of Lemma `accumulated Error Y`.
double accumulated_A1(const PaperConstants& c, double nubar2, int T, double beta, int B, double grad0_norm2);
/// The condition of Lemma `accumulatedErrorX` (and the Theorem):
/// eta < mu_F (1-rho^2)^3/(kappa_F sqrt(1632000 (L^2 + Phi^2))) [ARITH].
CheckResult check_accumulated_x_condition(double eta, const PaperConstants& c, const std::string& label);
/// `error accumulated Y` [MC] on an ensemble: its condition [ARITH]; NotApplicable when it fails
/// and (if `outside_condition`) the informative evaluation `error accumulated Y: outside condition`.
std::vector<CheckResult> check_error_accumulated_y(const Ensemble& e, const PaperConstants& c, bool outside_condition);
/// `accumulatedErrorX` [MC], same structure.
std::vector<CheckResult> check_accumulated_error_x(const Ensemble& e, const PaperConstants& c, bool outside_condition);
/// `accumulatedErrorX: pathwise` [PATH], every prefix T of a run:
/// sum_0^T ||theta^t - ..||^2 <= 4 G^2 eta^2/(mu_F^2 (1-rho^2)^3) sum_0^T ||d^t||^2 + 8 eta^2/(mu_F^2 (1-rho^2)^2)
/// sum_1^T ||y^t - ..||^2.
std::vector<CheckResult> check_accumulated_error_x_pathwise(const RunInstance& r, const PaperConstants& c);

/// `eq v1` and `eq v2` [MC] on an ensemble (two nubar^2 choices each).
std::vector<CheckResult> check_v1(const Ensemble& e, const PaperConstants& c);
std::vector<CheckResult> check_v2(const Ensemble& e, const PaperConstants& c);

/// The importance ratio the estimator uses: the paper's omega = p(tau|theta^t)/p(tau|theta^{t+1}),
/// or the swapped p(theta^{t+1})/p(theta^t) (a negative control).
enum class ImportanceRatio { Paper, Swapped };
/// E[||ebar^{t+1}||^2 | F_t] by joint enumeration of all agents' trajectories tau_i^{t+1} (tiny
/// models only), with e_i = v_i - grad V_i(theta_i), v_i^{t+1} from the momentum estimator with
/// the given ratio. `theta_t`, `theta_next`, `v_t` are d x n.
double enumerated_next_mean_error(const core::AgentModels& m, const Eigen::MatrixXd& theta_t,
                                  const Eigen::MatrixXd& theta_next, const Eigen::MatrixXd& v_t, double beta,
                                  double baseline, ImportanceRatio ratio);
/// The right side of the recursion identity: (1-beta)^2 ||ebar^t||^2 + (1/n^2) sum_i tr Cov(v_i^{t+1} | F_t)
/// (tr Cov from the moment DP of lib/, the paper's ratio).
double recursion_identity_rhs(const core::AgentModels& m, const Eigen::MatrixXd& theta_t,
                              const Eigen::MatrixXd& theta_next, const Eigen::MatrixXd& v_t, double beta,
                              double baseline);
/// `lemma jiang2021: recursion` [ID] on a run, k = 0..T-1: E[||ebar^{k+1}||^2 | F_k] from the exact
/// conditional means and covariances (B8, independence across agents) vs (1-beta)^2 ||ebar^k||^2
/// + (1/n^2) sum_i tr Cov(v_i^{k+1}) (the run's agent column 4).
std::vector<CheckResult> check_v_recursion_identity(const RunInstance& r);
/// `lemma jiang2021: recursion bound` [COND]: E[||ebar^{k+1}||^2 | F_k] <= (1-beta)^2 ||ebar^k||^2
/// + 2 beta^2 nubar^2/n + 4 Phi^2/n^2 ||theta^{k+1} - theta^k||^2 (nubar2_path).
std::vector<CheckResult> check_v_recursion_bound(const RunInstance& r, const PaperConstants& c);

/// A run (and an R-run ensemble) inside the step-size condition of `Error Y` /
/// `accumulated Error Y` (factor < 1 of the bound, found by halving until the run's own constants
/// satisfy it), or of `accumulatedErrorX` when `theorem_condition` is set; built from `seed`.
Ensemble inside_condition_ensemble(std::uint64_t seed, int R, bool theorem_condition);

}  // namespace mdnpg::proofs_checks
