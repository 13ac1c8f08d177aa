// MDNPG, Algorithm `alg: moentum pg`, with the index convention of NOTATION.md (theta^1
// computed explicitly during initialisation), in both settings of the paper: each agent i
// samples its own MDP (multi-task: P_i, r_i; collaborative: the joint dynamics with reward r_i)
// with its own copy theta_i of the shared parametrisation (tabular or product softmax).
//
// State after iteration t (t = 0..T): (theta^t, v^t, y^{t+1}, d^t = H^t y^{t+1}).
//   init:  theta_i^0 = theta0, v_i^0 = (1/B) sum_b g_i(tau_{i,b}^0 | theta^0), y^1 = W v^0,
//          d^0 = H^0 y^1, theta^1 = W (theta^0 + eta d^0)
//   step:  tau_i^{t+1} ~ p_i(.|theta_i^{t+1}),
//          v_i^{t+1} = beta g_i(tau|theta_i^{t+1}) + (1-beta)(v_i^t + g_i(tau|theta_i^{t+1}) - omega
//          g_i(tau|theta_i^t)), y^{t+2} = W (y^{t+1} + v^{t+1} - v^t), d^{t+1} = H^{t+1} y^{t+2}, theta^{t+2} = W
//          (theta^{t+1} + eta d^{t+1}).
// The same loop gives the baselines that share its structure: MDPGT (H = I), single-agent
// momentum NPG / PG (n = 1), and exact-gradient decentralized NPG / gradient tracking and a
// controlled-noise mode (v_i = grad V_i + noise of covariance sigma^2 I) via `GradientSource`.
// The method registry (methods.hpp) names each of these configurations (mdnpg, mdpgt, exact-npg,
// exact-gt, noisy-npg) and runs them through run_mdnpg's loop.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mdnpg/core/agent_models.hpp"
#include "mdnpg/core/communicator.hpp"
#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/preconditioner.hpp"
#include "mdnpg/core/run_status.hpp"
#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::core {

enum class GradientSource {
  Reinforce,      ///< the paper's stochastic estimators (momentum + importance weight)
  Exact,          ///< v_i^t = grad V_i(theta_i^t) exactly (exact gradient tracking / decentralized NPG)
  ExactPlusNoise  ///< v_i^t = grad V_i(theta_i^t) + sigma xi, xi ~ N(0, I) (controlled noise)
};

struct MdnpgOptions {
  double step_size = 0.001;  ///< eta; chosen so that MDNPG improves the paper-reward GridWorld (the released code
                             ///< rescales to a KL radius instead)
  double momentum = 0.2;     ///< beta; the released code's 0.2 (reference README)
  int batch_size = 1;        ///< B of the initial minibatch; the released code's B = 1
  int iterations = 100;      ///< T: iterations t = 0..T are recorded
  double baseline = 0.0;     ///< b_i of eq. `eq: grad2` (the same for all agents)
  PreconditionerOptions preconditioner{};  ///< H_i^t; Identity gives MDPGT
  ImportanceWeightOptions importance{};    ///< clipping off by default (Algorithm 1 as analysed)
  GradientSource gradient = GradientSource::Reinforce;
  double noise_sigma = 0.0;  ///< sigma of ExactPlusNoise
  std::uint64_t seed = 0;    ///< root seed; agent i uses the stream derive_seed(seed, i)
  /// H_i^t from the one-trajectory sampled Fisher of the paper's experiments (the trajectory
  /// tau_i^t the estimator used) instead of the exact F_i(theta_i^t).
  bool sampled_fisher = false;
  int threads = 1;  ///< agents are processed in parallel; results are bit-identical for any count
  /// lambda of the entropy-regularized objective J_lambda = V + lambda G (baselines.hpp, section 1):
  /// 0 (the default) is Algorithm 1 on V. With lambda > 0 every per-trajectory estimator of the loop
  /// is g_lambda(tau|theta) = g(tau|theta) + lambda g_G(tau|theta) (entropy_regularized_gradient,
  /// unbiased for grad J_lambda), the importance-weighted one included:
  ///   v^{t+1} = beta g_lambda(tau|theta^{t+1}) + (1-beta)(v^t + g_lambda(tau|theta^{t+1}) - omega
  ///   g_lambda(tau|theta^t)).
  /// So MDNPG ascends J_lambda, whose maximizer is a stochastic policy: the estimator's variance
  /// persists where the iterates go (the variance-dominated rate study, verify/rate_controls.hpp).
  /// Needs the Reinforce source and a joint-space model. The records stay those of V.
  double entropy_weight = 0.0;
};

/// Throws InvalidInput naming the option: the common options (eta, T, B, b, threads) by
/// validate(CommonOptions) and momentum, noise-sigma, clip by their specs (methods.hpp), the
/// preconditioner by validate(PreconditionerOptions); num_agents >= 1.
void validate(const MdnpgOptions& o, int num_agents);

/// One recorded iteration t (the records of NOTATION.md, the summary level). All gradients are exact (tabular/).
struct IterationRecord {
  int t = 0;
  double value_at_mean = 0;              ///< V(thetabar^t), V = (1/n) sum_i V_i
  double grad_norm2_avg = 0;             ///< (1/n) sum_i ||grad V(theta_i^t)||^2 (global V at each copy)
  double grad_norm2_at_mean = 0;         ///< ||grad V(thetabar^t)||^2
  double consensus_error = 0;            ///< ||theta^t - 1 (x) thetabar^t||^2
  double tracking_error = 0;             ///< ||y^{t+1} - 1 (x) ybar^{t+1}||^2
  double direction_norm2 = 0;            ///< ||d^t||^2
  double mean_direction_norm2 = 0;       ///< ||dbar^t||^2
  double estimator_error = 0;            ///< ||v^t - gradtilde V(theta^t)||^2 (stacked, agent i vs grad V_i(theta_i))
  double mean_estimator_error = 0;       ///< ||vbar^t - gradbar V(theta^t)||^2
  double step_norm2 = 0;                 ///< ||theta^{t+1} - theta^t||^2
  double tracker_identity_residual = 0;  ///< max |ybar^{t+1} - vbar^t|  (needs 1^T W = 1^T)
  double mean_update_identity_residual = 0;  ///< max |thetabar^{t+1} - thetabar^t - eta dbar^t|
  double omega_mean = 1;                     ///< mean over agents of omega_i^t (1 at t = 0)
  /// The exact fields (value_at_mean, grad_norm2_avg, grad_norm2_at_mean, estimator_error,
  /// mean_estimator_error) were computed at this t (RunControl::exact_every); when false they are
  /// NaN, written as JSON null. Not itself written: the nulls say it.
  bool exact = true;
};

/// The full state of iteration t (the index convention of NOTATION.md): (theta^t, v^t, y^{t+1}, d^t), each d x n.
struct IterationState {
  int t = 0;
  Eigen::MatrixXd theta, v, y, d;
  /// tau_i^t, the trajectory behind v_i^t (for t = 0 the first of the initial batch), per agent;
  /// empty for the exact-gradient sources and for baselines.
  std::vector<Trajectory> trajectories;
  /// At t = 0 only: the initial minibatch {tau_{i,b}^0}, B per agent (trajectories[i] is its first).
  std::vector<std::vector<Trajectory>> initial_batch;
  std::vector<double> omega;  ///< omega_i^t = omega(tau_i^t | theta_i^{t-1}, theta_i^t) (1 at t = 0)
  /// Exact quantities of the records of NOTATION.md (only when RunControl::exact_detail is set; empty otherwise).
  struct ExactDetail {
    Eigen::MatrixXd grad_local;     ///< grad V_i(theta_i^t), d x n (gradtilde V)
    Eigen::MatrixXd grad_global;    ///< grad V(theta_i^t) of V = mean_j V_j at each copy, d x n
    Eigen::VectorXd grad_at_mean;   ///< grad V(thetabar^t)
    double value_at_mean_next = 0;  ///< V(thetabar^{t+1})
    /// Per agent i (rows), columns: lambda_min(F_i), lambda_max(F_i) (undamped, exact),
    /// Var(g_i(.; theta_i^t)) (the path nu_i^2), Var(omega(.|theta_i^t, theta_i^{t+1})) under theta_i^{t+1},
    /// and given F_t: tr Cov(v_i^{t+1}), E||v_i^{t+1} - v_i^t||^2, E||v_i^{t+1} - grad V_i(theta_i^{t+1})||^2.
    Eigen::MatrixXd agent;                    ///< n x 7
    double expected_next_tracking_error = 0;  ///< E[||y^{t+2} - 1 (x) ybar^{t+2}||^2 | F_t] (B12)
  };
  ExactDetail exact;
};
inline constexpr int kAgentDetailColumns = 7;

/// What every method returns (run_mdnpg, the baselines of baselines.hpp, the method registry of
/// methods.hpp).
struct RunResult {
  std::vector<IterationRecord> records;        ///< t = 0..T
  Eigen::MatrixXd theta_final;                 ///< theta^{T+1}, d x n
  std::vector<Eigen::MatrixXd> theta_history;  ///< theta^t, t = 0..T (kept when keep_iterates)
  std::uint64_t seed = 0;
  int completed_iterations = 0;  ///< T + 1 when the run finished
  RunStatus status;              ///< completed, or where a quantity became non-finite (run_status.hpp)
};
/// The former name, kept for verify/src/rate.cpp and core/value_propagation.hpp.
using MdnpgResult = RunResult;

struct RunControl {
  bool keep_iterates = false;  ///< keep every theta^t (the paper's output rule draws from them)
  /// Compute IterationState::exact (costly: moment DPs per agent and iteration; for lemma checks
  /// on small models). Needs the Reinforce gradient source without clipping for the moments of v.
  bool exact_detail = false;
  std::function<void(int t, int T)> progress;  ///< called after each iteration (terminal display)
  /// Called after each iteration with its record and full state (traces are written from here,
  /// so an interrupted run has written every finished iteration).
  std::function<void(const IterationRecord&, const IterationState&)> on_iteration;
  /// Exact records at a cadence: the exact fields of IterationRecord (V and grad V of the global
  /// objective at the mean and at every copy: n + 1 evaluations of n models; the estimator errors)
  /// are computed at t = 0, K, 2K, ... and at t = T, and are NaN (JSON null) at the other t;
  /// K = 0: at no t. The exact analysis an algorithm needs itself (an exact gradient or Fisher) is
  /// still done. The iterates, the random streams and every other field are the same for every
  /// K (tested bit for bit); exact_detail needs K = 1.
  int exact_every = 1;
  bool exact_at(int t, int T) const { return exact_every > 0 && (t % exact_every == 0 || t == T); }
};

/// The paper's output rule: theta_out uniform over {theta_i^t : i < n, t = 0..T}. Returns (i, t)
/// drawn from its own stream of `seed` (independent of the agents' streams).
std::pair<int, int> draw_output_index(int num_agents, int T, std::uint64_t seed);

/// Runs MDNPG (or the baseline its options select) from theta^0 = theta0 for every agent.
/// Validates the options (validate above), the models and theta0, then runs.
RunResult run_mdnpg(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                    const MdnpgOptions& options, const RunControl& control = {});

namespace detail {
/// run_mdnpg for options validated already (the method registry validates each option once,
/// when it configures a method; methods.hpp): checks the models and theta0 only.
RunResult run_mdnpg(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                    const MdnpgOptions& options, const RunControl& control);
}  // namespace detail

}  // namespace mdnpg::core
