// The modelling identities of Sections 1 and 2.1 of the paper: the likelihood-ratio
// gradient and REINFORCE with a baseline (`eq: grad1`, `eq: grad2`), the importance weight
// (`eq important sampling`) and the conditional-mean recursion of the momentum estimator it
// implies, the KL / quadratic approximation of the NPG subproblem (`penalized KL`,
// `npg optimization`), the vanishing cross terms of the Fisher matrix (`fim 2`), the averaged and
// discounted Fisher matrices (`eq limit`, `eq discounted FIM`), the block-diagonal Fisher of
// collaborative RL (`lemma: FIM`, eq. `eq: lemmafim`) and the dynamic average consensus of exact
// gradient tracking (`eq: gt`).
//
// Every check takes its inputs explicitly (points (model, theta), estimators, Fisher matrices,
// mixing matrices), so that a test can pass a corrupted input as the negative control. Files are
// named after the labels: model_grad2.cpp, model_important_sampling.cpp, model_momentum_mean.cpp,
// model_npg_optimization.cpp, model_fim_2.cpp, model_fim_limit.cpp, model_lemma_fim.cpp,
// model_gt.cpp; shared helpers in model_common.cpp.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mdnpg/core/sampling.hpp"
#include "mdnpg/proofs_checks/check_result.hpp"
#include "mdnpg/proofs_checks/checks.hpp"
#include "mdnpg/proofs_checks/instance.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/factored.hpp"

namespace mdnpg::proofs_checks {

/// The block-diagonal Fisher matrix F as a dense dim x dim matrix (BlockFisher::to_dense is row-major).
Eigen::MatrixXd dense_fisher(const tabular::BlockFisher<double>& F);

/// One evaluation point: an agent's model and a parameter of the shared parametrisation.
struct ModelPoint {
  tabular::TabularMdp mdp;
  std::shared_ptr<const tabular::SoftmaxParametrization> param;
  std::vector<double> theta;
  std::string where;  ///< run description, agent and t (or the tiny model and its seed)
  tabular::SoftmaxPolicy<double> policy() const { return {param, theta}; }
};
/// A pair (theta_old, theta_new) = (theta_i^t, theta_i^{t+1}) of one agent on one model.
struct ModelPair {
  tabular::TabularMdp mdp;
  std::shared_ptr<const tabular::SoftmaxParametrization> param;
  std::vector<double> theta_old, theta_new;
  std::string where;
};

/// Agent i's model and theta_i^t for every agent and up to `max_iterates` iterates t spread over
/// 0..T (the first, the last and evenly spaced ones between).
std::vector<ModelPoint> run_points(const RunInstance& r, int max_iterates);
/// (theta_i^t, theta_i^{t+1}) for every agent and up to `max_steps` steps spread over 0..T.
std::vector<ModelPair> run_pairs(const RunInstance& r, int max_steps);
/// Tiny models for enumeration (NOTATION.md B6): `count` Garnets (S=3, A=2, branching 2, H=4,
/// gamma=0.9; (SA)^H S = 3888 sequences, 768 of positive probability) with a random theta each
/// (entries N(0,1)), from `seed`.
std::vector<ModelPoint> tiny_points(std::uint64_t seed, int count);
/// Pairs on the same tiny models: theta_new = theta_old + a random step of size `step`.
std::vector<ModelPair> tiny_pairs(std::uint64_t seed, int count, double step);
/// A real MDNPG run on tiny models (3 Garnets S=3, A=2, H=4 on the lazy 3-ring W = (2I + A)/4,
/// eta = 0.5, beta = 0.3, b = 0.25, T = 6): its trajectories can be enumerated.
RunInstance tiny_run(std::uint64_t seed);

/// A trajectory visited by enumeration as a core::Trajectory (for the sampled estimators).
core::Trajectory to_trajectory(const tabular::TrajectoryVisit& v);

/// A per-trajectory gradient estimator g(tau | theta) (the REINFORCE of `eq: grad2` by default).
using GradientEstimator = std::function<std::vector<double>(
    const core::Trajectory&, const tabular::SoftmaxPolicy<double>&, double gamma, double baseline)>;
/// lib's core::reinforce_gradient.
GradientEstimator reinforce_estimator();

/// A forward moment DP (NOTATION.md B8, first moment only), independent of lib's estimators and of
/// the exact-gradient code:
///   E_{tau ~ p(.|sampling)}[ w(tau) S_score(tau) (R(tau) - b) ],
/// w = prod_h pi_weight(a^h|s^h)/pi_sampling(a^h|s^h) when `weight` is given (1 otherwise),
/// S_score = sum_h grad log pi_score(a^h|s^h), R = sum_h gamma^h r^h. With sampling = theta_new,
/// score = weight = theta_old it is E_new[omega g(.|theta_old)]; without weight, E_new[g(.|theta_old)].
std::vector<double> weighted_score_return_mean(const tabular::TabularMdp& mdp,
                                               const tabular::SoftmaxPolicy<double>& sampling,
                                               const tabular::SoftmaxPolicy<double>& score,
                                               const tabular::SoftmaxPolicy<double>* weight, double baseline);

/// `eq: grad1` / `eq: grad2`: E[g] = grad V for each baseline b, three routes: the exact gradient
/// (B4) vs central differences of V (B3) vs the moment-DP mean of REINFORCE (B8), and, where the
/// model is small enough (<= 2e5 trajectories), vs the enumeration mean of `estimator` (B6).
std::vector<CheckResult> check_grad2(const std::vector<ModelPoint>& points, const std::vector<double>& baselines,
                                     const GradientEstimator& estimator, const std::string& label);

/// `eq important sampling`: on pairs (theta_old, theta_new), tau ~ p(.|theta_new):
/// ||E[g(.|theta_old)] - grad V(theta_old)|| > 0 (the bias, an inequality from zero),
/// E[omega g(.|theta_old)] = grad V(theta_old), E[omega] = 1, Var(omega) = E[(omega - 1)^2], with
/// omega = `log_omega`(tau, old, new) exponentiated (lib's log_importance_weight by default).
/// Enumeration where the model is small, the moment DP (and B7 for the moments of omega) otherwise.
using LogWeight = std::function<double(const core::Trajectory&, const tabular::SoftmaxPolicy<double>& old_p,
                                       const tabular::SoftmaxPolicy<double>& new_p)>;
LogWeight paper_log_weight();    ///< lib's log_importance_weight: log p_old/p_new
LogWeight swapped_log_weight();  ///< the negative control: log p_new/p_old
std::vector<CheckResult> check_important_sampling(const std::vector<ModelPair>& pairs, double baseline,
                                                  const LogWeight& log_omega);

/// `eq important sampling: momentum mean` (derived): per step t and agent i of a run,
/// E[v_i^{t+1} | F_t] - grad V_i(theta_i^{t+1}) = (1 - beta)(v_i^t - grad V_i(theta_i^t)).
/// The conditional mean is computed by enumerating tau over p(.|theta_i^{t+1}) and evaluating
/// `estimate` (lib's core::momentum_estimate by default) when the model is small, and by the
/// weighted moment DP otherwise. `estimate` returns v^{t+1} from (tau, v^t, theta^t, theta^{t+1}).
using MomentumEstimator = std::function<std::vector<double>(
    const core::Trajectory&, const std::vector<double>& v_prev, const tabular::SoftmaxPolicy<double>& theta_prev,
    const tabular::SoftmaxPolicy<double>& theta, double gamma, double baseline, double beta)>;
MomentumEstimator paper_momentum_estimator();       ///< lib's core::momentum_estimate (no clipping)
MomentumEstimator unweighted_momentum_estimator();  ///< negative control: omega replaced by 1
std::vector<CheckResult> check_momentum_mean(const RunInstance& r, int max_steps, const MomentumEstimator& estimate);

/// `opti 1`: theta^t + eta grad V(theta^t) minimizes <-grad V, theta - theta^t> + ||theta - theta^t||^2/(2 eta):
/// stationarity of the claimed minimizer and f(theta* + delta) - f(theta*) = ||delta||^2/(2 eta),
/// with the exact gradient, eta in {1e-3, 0.05, 1}. `minimizer` is the update under test
/// (paper_pg_update(); a wrong update is the negative control).
using PgMinimizer =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& theta, const Eigen::VectorXd& grad, double eta)>;
PgMinimizer paper_pg_update();
std::vector<CheckResult> check_opti_1(const std::vector<ModelPoint>& points, const PgMinimizer& minimizer,
                                      std::uint64_t seed);

/// `npg optimization` (with `penalized KL`): the exact trajectory KL(p_theta || p_{theta+s u}) (B9)
/// against the paper's quadratic (s u)^T F (s u) and against (1/2)(s u)^T F (s u), F = `fisher`
/// (the trajectory Fisher H F_avg of `fim 2` by default), for s -> 0 (Richardson limit of the
/// ratio); and the range condition ||F F^+ grad V - grad V|| = 0 (with `gradient_shift` added to
/// grad V: 0 normally; a null-space vector is the negative control).
using FisherFn = std::function<Eigen::MatrixXd(const tabular::TabularMdp&, const tabular::SoftmaxPolicy<double>&)>;
FisherFn trajectory_fisher();  ///< H F of eq. `fim 2` (B5 times H)
FisherFn discounted_fisher();  ///< eq. `discounted FIM` (the negative control for the KL)
std::vector<CheckResult> check_npg_optimization(const std::vector<ModelPoint>& points, const FisherFn& fisher,
                                                std::uint64_t seed);
std::vector<CheckResult> check_npg_range(const std::vector<ModelPoint>& points,
                                         const std::function<Eigen::VectorXd(const ModelPoint&)>& gradient_shift);

/// `fim 2`: E[(sum_h psi_h)(sum_h psi_h)^T w] = E[sum_h psi_h psi_h^T w] by enumeration, and = H F
/// (B5) for w = 1. `times_return` = true puts the return R(tau) in w (the negative control: its
/// cross terms do not vanish).
std::vector<CheckResult> check_fim_2(const std::vector<ModelPoint>& points, bool times_return);

/// `eq limit`: (1/H) E[sum_{h<H} psi psi^T] -> E_{s~d^pi, a~pi}[psi psi^T], d^pi stationary (by an
/// eigenvector of P_pi^T), for H = 2^k; reports the rate (||F_H - F_stat|| H) and checks the
/// Richardson limit 2 F_{2H} - F_H. `target` replaces d^pi (the negative control passes rho0).
std::vector<CheckResult> check_fim_limit(const std::vector<ModelPoint>& points,
                                         const std::function<Eigen::VectorXd(const ModelPoint&)>& target);
/// d^pi, the stationary distribution of P_pi (empty when not unique: eigenvalue 1 repeated or
/// another eigenvalue on the unit circle).
Eigen::VectorXd stationary_distribution(const tabular::TabularMdp& mdp, const tabular::SoftmaxPolicy<double>& policy);

/// `eq discounted FIM`: F_disc = E[sum_h gamma^h psi psi^T] (as written) vs the Geo(1-gamma) mixture
/// E_{H~Geo}[E[sum_{h<H} psi psi^T | H]] (support {1, 2, ...}) vs `factor` E_{s~d_rho}[psi psi^T].
/// The paper's statement is factor = 1; the corrected one is factor = 1/(1-gamma). The Geo mixture
/// is evaluated only in the as-written call (corrected_factor = false).
std::vector<CheckResult> check_discounted_fim(const std::vector<ModelPoint>& points, bool corrected_factor);

/// `lemma: FIM` / `eq: lemmafim`: the exact Fisher (B5) of `policy` over joint actions, restricted
/// to the per-agent coordinates `blocks` (agent j's local action a_j has `action_sizes[j]` values,
/// joint action row-major, agent 1 most significant), is block diagonal with blocks
/// (1/H) E[sum_h grad log pi_j grad log pi_j^T] (pi_j the marginal of agent j's action): the max
/// off-block entry, and the max deviation of the diagonal blocks.
std::vector<CheckResult> check_lemma_fim(const ModelPoint& point, const std::vector<tabular::ParamBlock>& blocks,
                                         const std::vector<int>& action_sizes);
/// `lemma: FIM` on a factored collaborative model at its own size (the paper's n = 5 cooperative
/// navigation, where the joint space is not enumerated): check_lemma_fim on every pair chain
/// (j, k) under the pair's product policy (tabular::pair_parameters), and the factored Fisher
/// (blockdiag_j of the agents' own chains, tabular::analyze_agent) against the diagonal blocks of
/// the pair chains of `pairs_of` folded onto the local parameters (a second route: the pair
/// chain's marginal). `pairs_of` is `model` itself in the suite; a test passes another model (a
/// wrong slip) as the negative control.
std::vector<CheckResult> check_lemma_fim_factored(const tabular::FactoredModel& model,
                                                  const tabular::FactoredModel& pairs_of,
                                                  const std::vector<double>& theta, const std::string& where);
/// Agent j's local action a_j in joint action `joint` (row-major, agent 1 most significant; eq. pi1).
int local_action(int joint, const std::vector<int>& sizes, std::size_t j);
/// The proof of Lemma `lemma: FIM` as a chain (src/lemma_fim_steps.cpp): one result per printed
/// step, labelled "lemma: FIM: step ..." and "lemma: FIM: chain", on an enumerable point (the
/// trajectory steps are NotApplicable above 200000 trajectories).
std::vector<ProofStep> lemma_fim_step_labels();
std::vector<CheckResult> check_lemma_fim_steps(const ModelPoint& point, const std::vector<tabular::ParamBlock>& blocks,
                                               const std::vector<int>& action_sizes);
/// The negative control of `lemma: FIM`: a joint softmax that is not a product, pi(a|s) ∝
/// exp(sum_j theta_[j](s, a_j) + c phi(s, a)) with a fixed interaction feature phi (its own last
/// coordinate, value c), as a log-linear softmax; per-agent coordinates = all but the last.
ModelPoint coupled_joint_softmax(const tabular::TabularMdp& joint, const std::vector<int>& action_sizes,
                                 const std::vector<double>& per_agent_theta, double c);

/// `eq: gt` (dynamic average consensus): (1/n) sum_i y_i^{t+1} = (1/n) sum_i grad V_i(theta_i^t)
/// on a run with exact gradients (grad V_i recomputed here from the models, B4).
std::vector<CheckResult> check_gt(const RunInstance& r);
/// The run of eq. `eq: gt`: exact gradients, identity preconditioner, the given W.
RunInstance gradient_tracking_run(const core::AgentModels& models, const Eigen::MatrixXd& W, double eta, int T,
                                  const std::string& description);

}  // namespace mdnpg::proofs_checks
