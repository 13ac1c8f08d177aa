// The baselines of the paper's experiments (§ experiments, issue #4) that do not share MDNPG's
// loop (MDPGT, single-agent momentum NPG/PG and exact decentralized NPG / gradient tracking are
// options of run_mdnpg, see mdnpg.hpp). Each has an Options struct (defaults and their source
// documented beside them and in lib/BASELINES.md), a `validate` (the common options by
// validate(CommonOptions), its own by their specs in methods.hpp), and a `run_*` returning
// RunResult with one IterationRecord per iteration t = 0..T. The method registry (methods.hpp)
// runs them by name: entropy-pg, centralized-pg, centralized-npg, srvr-npg, ppo. All records are computed with the
// exact layer (tabular/); a field that does not apply to an algorithm is NaN (listed per
// algorithm below and in BASELINES.md).
//
//  1. Decentralized PG with entropy regularization (Zeng et al. 2021, the paper's "PG with
//     entropy regularization"): theta_i^{t+1} = sum_j W_ij theta_j^t + eta g_i^t.
//  2. Centralized exact PG and exact NPG on V = (1/n) sum_i V_i, F = (1/n) sum_i F_i.
//  3. SRVR-NPG (Liu, Zhang, Basar, Yin 2020), single agent, exact-Fisher preconditioner.
//  4. PPO-clip (Schulman et al. 2017), single agent.
// Value propagation (Qu et al. 2019) has its own header, value_propagation.hpp.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "mdnpg/core/agent_models.hpp"
#include "mdnpg/core/communicator.hpp"
#include "mdnpg/core/estimators.hpp"
#include "mdnpg/core/mdnpg.hpp"
#include "mdnpg/core/preconditioner.hpp"
#include "mdnpg/core/sampling.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::core {

// ---------------------------------------------------------------------------------------------
// 1. Entropy regularization
//
// Regularised objective of agent i (our choice; it is exactly computable by the existing DPs):
//   J_lambda(theta) = V(theta) + lambda G(theta),  G(theta) = E[sum_{h<H} gamma^h Ent(s^h)],
//   Ent(s) = -sum_a pi(a|s) log pi(a|s)  (the discounted entropy of the visited states).
// Sampled gradient of G (unbiased; score-function for the state distribution plus the pathwise
// derivative of Ent at each visited state):
//   g_G(tau) = S(tau) E(tau) + sum_{h<H} gamma^h grad Ent(s^h),
//   S(tau) = sum_{h<H} psi(s^h, a^h), E(tau) = sum_{h<H} gamma^h Ent(s^h),
//   grad Ent(s) = -Phi_s (pi_s o (log pi_s + Ent(s)))  (= -pi_b (log pi_b + Ent(s)) at theta_{s,b}
//   for tabular softmax).
// Exact counterpart: G is the value of the same MDP with reward Ent(s) on every entry of row
// (s, a) (frozen at theta), so grad G = policy_gradient(frozen MDP) + sum_h gamma^h sum_s
// d_h(s) grad Ent(s).
// ---------------------------------------------------------------------------------------------

/// Ent(s) = -sum_a pi(a|s) log pi(a|s) from a policy table.
double policy_entropy(const tabular::PolicyTable<double>& pi, int s);

/// g_G(tau) above (length d): the sampled gradient of G(theta) = E[sum_h gamma^h Ent(s^h)].
std::vector<double> entropy_bonus_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                           double gamma);
/// The same with the policy's table given (tabular::policy_table(policy), e.g. the one tau was
/// drawn from): no second table per call.
std::vector<double> entropy_bonus_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                           const tabular::PolicyTable<double>& tab, double gamma);

/// g(tau) = reinforce_gradient(tau, policy, gamma, baseline) + lambda g_G(tau): unbiased for
/// grad J_lambda for any constant baseline.
std::vector<double> entropy_regularized_gradient(const Trajectory& tau, const tabular::SoftmaxPolicy<double>& policy,
                                                 double gamma, double baseline, double lambda);

/// Exact J_lambda, V, G and their gradients (DP, O(H nnz) plus O(H S A)).
struct EntropyRegularizedExact {
  double value = 0;                          ///< V(theta)
  double entropy = 0;                        ///< G(theta)
  double regularized_value = 0;              ///< V + lambda G
  std::vector<double> value_gradient;        ///< grad V
  std::vector<double> entropy_gradient;      ///< grad G
  std::vector<double> regularized_gradient;  ///< grad V + lambda grad G
};
EntropyRegularizedExact exact_entropy_regularized(const tabular::TabularMdp& mdp,
                                                  const tabular::SoftmaxPolicy<double>& policy, double lambda);

/// Decentralized PG with entropy regularization (DGD form of Zeng et al. 2021):
///   theta_i^{t+1} = sum_j W_ij theta_j^t + eta g_i^t,  g_i^t = (1/B) sum_b g(tau_{i,b}^t | theta_i^t)
/// with tau ~ p_i(.|theta_i^t) and g the entropy-regularized estimator above.
/// Records: value_at_mean / grad_norm2_* use the UNREGULARISED global V (the paper's metric);
/// direction = g^t (d x n), estimator_error = ||g^t - grad J_lambda,i(theta_i^t)||^2 (stacked,
/// agent i's own regularised objective); tracking_error, tracker_identity_residual and
/// omega_mean are NaN (no tracker, no importance weights);
/// mean_update_identity_residual = max|thetabar^{t+1} - thetabar^t - eta gbar^t| (needs 1^T W = 1^T).
struct EntropyPgOptions {
  double step_size = 0.001;      ///< eta; MdnpgOptions' default, so that runs compare at equal eta (paper gives none)
  double entropy_weight = 0.01;  ///< lambda; a conventional small weight (the paper reports no value)
  int batch_size = 1;            ///< B per agent and iteration; MDNPG's B = 1 (equal samples per iteration)
  int iterations = 100;          ///< T; MdnpgOptions' default
  double baseline = 0.0;         ///< b of eq. `eq: grad2`
  std::uint64_t seed = 0;        ///< root seed; agent i uses derive_seed(seed, i)
};
void validate(const EntropyPgOptions& o, int num_agents);
RunResult run_entropy_regularized_pg(const AgentModels& models, const Communicator& comm,
                                     const std::vector<double>& theta0, const EntropyPgOptions& options,
                                     const RunControl& control = {});

// ---------------------------------------------------------------------------------------------
// 2. Centralized exact PG / NPG
// ---------------------------------------------------------------------------------------------

enum class CentralizedMethod {
  PolicyGradient,        ///< theta^{t+1} = theta^t + eta grad V(theta^t)
  NaturalPolicyGradient  ///< theta^{t+1} = theta^t + eta H(F(theta^t)) grad V(theta^t)
};

/// V = (1/n) sum_i V_i (eq. `eq: marl1`) and F = (1/n) sum_i F_i (horizon-averaged Fisher of each
/// agent's model at the common theta; for tabular softmax this is blockdiag_s cbar_s (diag pi_s -
/// pi_s pi_s^T) with cbar the mean occupancy). Records use n = 1 semantics: consensus_error = 0,
/// direction = mean direction = d^t, estimator_error = mean_estimator_error = 0 (exact gradient),
/// tracking_error, tracker_identity_residual and omega_mean NaN.
struct CentralizedExactOptions {
  CentralizedMethod method = CentralizedMethod::NaturalPolicyGradient;
  double step_size = 0.001;                ///< eta; MdnpgOptions' default
  int iterations = 100;                    ///< T
  PreconditionerOptions preconditioner{};  ///< NPG only: damped (default, as MDNPG) or pseudo-inverse
};
void validate(const CentralizedExactOptions& o);
RunResult run_centralized_exact(const AgentModels& models, const std::vector<double>& theta0,
                                const CentralizedExactOptions& options, const RunControl& control = {});

// ---------------------------------------------------------------------------------------------
// 3. SRVR-NPG
// ---------------------------------------------------------------------------------------------

/// One SARAH step of SRVR-PG/NPG (Liu et al. 2020, with the paper's omega convention):
///   v^t = v^{t-1} + (1/B) sum_b [g(tau_b|theta^t) - omega(tau_b|theta^{t-1},theta^t) g(tau_b|theta^{t-1})],
/// tau_b ~ p(.|theta^t), omega = p(tau|theta^{t-1}) / p(tau|theta^t) (clipped if iw.clip > 0).
/// `mean_omega`, if given, receives the mean omega of the batch.
std::vector<double> srvr_estimate(const std::vector<Trajectory>& batch, const std::vector<double>& v_prev,
                                  const tabular::SoftmaxPolicy<double>& theta_prev,
                                  const tabular::SoftmaxPolicy<double>& theta, double gamma, double baseline,
                                  const ImportanceWeightOptions& iw = {}, double* mean_omega = nullptr);

/// Single agent (models.mdps.size() == 1). Epoch start (t % m == 0): v^t = (1/N) sum g(tau|theta^t)
/// over N fresh trajectories; otherwise the SARAH step with B fresh trajectories at theta^t.
/// d^t = H(F(theta^t)) v^t with the EXACT Fisher (Liu et al. estimate F from samples; the exact
/// one removes that noise, as MDNPG's implementation here does), theta^{t+1} = theta^t + eta d^t.
/// Records: consensus 0; estimator_error = ||v^t - grad V(theta^t)||^2; omega_mean = mean omega
/// of the minibatch (1 at epoch starts); tracking_error, tracker_identity_residual NaN.
struct SrvrNpgOptions {
  double step_size = 0.001;  ///< eta; MdnpgOptions' default
  int epoch_length = 10;     ///< m; our choice (Liu et al. tie m to the target accuracy; the paper gives none)
  int reference_batch = 10;  ///< N at each epoch start; our choice (N = m B), the paper gives none
  int minibatch = 1;         ///< B inside an epoch; MDNPG's B = 1
  int iterations = 100;      ///< T
  double baseline = 0.0;     ///< b of eq. `eq: grad2`
  PreconditionerOptions preconditioner{};  ///< as MDNPG (damped exact Fisher)
  ImportanceWeightOptions importance{};    ///< off by default
  std::uint64_t seed = 0;                  ///< the single agent uses derive_seed(seed, 0)
};
void validate(const SrvrNpgOptions& o);
RunResult run_srvr_npg(const AgentModels& models, const std::vector<double>& theta0, const SrvrNpgOptions& options,
                       const RunControl& control = {});

// ---------------------------------------------------------------------------------------------
// 4. PPO-clip
// ---------------------------------------------------------------------------------------------

enum class PpoBaseline {
  BatchMean,  ///< b = mean of Ghat_h^k over the iteration's samples (constant within an iteration)
  Fixed       ///< b = PpoOptions::baseline
};

/// One (s^h, a^h) sample of trajectory k with A_h^k = Ghat_h^k - b, Ghat_h = sum_{l>=h} gamma^{l-h} r^l
/// (returns-to-go, discounted from h as in Schulman et al. 2017; the gamma^h of grad V is not
/// applied, so the PPO direction is not an unbiased estimate of grad V_H).
struct PpoSample {
  int state = 0, action = 0;
  double log_pi_old = 0;
  double advantage = 0;
};
/// Samples of a batch under theta_old (its table), with the baseline chosen as described.
std::vector<PpoSample> ppo_samples(const std::vector<Trajectory>& batch, const tabular::PolicyTable<double>& pi_old,
                                   double gamma, PpoBaseline kind, double fixed_baseline);

/// L(theta) = mean over samples of min(r A, clip(r, 1-eps, 1+eps) A), r = pi_theta(a|s)/pi_old(a|s),
/// and its gradient: r A psi(s,a) if the sample is unclipped, 0 if clipped (A >= 0 and r > 1+eps,
/// or A < 0 and r < 1-eps; at the boundary the unclipped branch is taken).
struct PpoSurrogate {
  double value = 0;
  std::vector<double> gradient;
  int clipped = 0;  ///< samples whose gradient was zeroed
};
PpoSurrogate ppo_surrogate(const std::vector<PpoSample>& samples, const tabular::SoftmaxPolicy<double>& theta,
                           double clip);

/// Each iteration: K trajectories at theta^t, then E epochs theta <- theta + eta grad L(theta)
/// (full batch), theta^{t+1} = final theta. Records: d^t = (theta^{t+1} - theta^t)/eta (the sum
/// of the epoch gradients), consensus 0; estimator_error, mean_estimator_error, tracking_error,
/// tracker_identity_residual, omega_mean NaN (the direction estimates no exact quantity).
struct PpoOptions {
  double step_size = 0.01;   ///< eta of each epoch's ascent step (tabular, plain gradient: our choice)
  int epochs = 10;           ///< E; Schulman et al. 2017, MuJoCo setting (10 epochs)
  int num_trajectories = 8;  ///< K per iteration; our choice (small, tabular)
  double clip = 0.2;         ///< eps; Schulman et al. 2017 (their best, eps = 0.2)
  int iterations = 100;      ///< T
  PpoBaseline baseline_kind = PpoBaseline::BatchMean;
  double baseline = 0.0;   ///< used when baseline_kind == Fixed
  std::uint64_t seed = 0;  ///< the single agent uses derive_seed(seed, 0)
};
void validate(const PpoOptions& o);
RunResult run_ppo_clip(const AgentModels& models, const std::vector<double>& theta0, const PpoOptions& options,
                       const RunControl& control = {});

namespace detail {
/// The run_* above for options validated already (the method registry validates each option
/// once, when it configures a method; methods.hpp): they check the models and theta0 only.
RunResult run_entropy_regularized_pg(const AgentModels& models, const Communicator& comm,
                                     const std::vector<double>& theta0, const EntropyPgOptions& options,
                                     const RunControl& control);
RunResult run_centralized_exact(const AgentModels& models, const std::vector<double>& theta0,
                                const CentralizedExactOptions& options, const RunControl& control);
RunResult run_srvr_npg(const AgentModels& models, const std::vector<double>& theta0, const SrvrNpgOptions& options,
                       const RunControl& control);
RunResult run_ppo_clip(const AgentModels& models, const std::vector<double>& theta0, const PpoOptions& options,
                       const RunControl& control);
}  // namespace detail

}  // namespace mdnpg::core
