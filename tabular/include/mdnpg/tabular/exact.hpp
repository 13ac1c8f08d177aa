// The exact calculus of a finite-horizon MDP under a softmax policy: no sampling anywhere.
// Every function is templated on the scalar type T and explicitly instantiated for double,
// long double and Quad (113-bit); see NOTATION.md (exact building blocks) for the B-numbers cited below.
//
// Conventions (paper §1): a trajectory is tau = (s^0, a^0, ..., s^{H-1}, a^{H-1}, s^H),
// r^h = r(s^h, a^h, s^{h+1}), R(tau) = sum_{h<H} gamma^h r^h and V_H(theta) = E[R(tau)]
// (eq. `eq: rleq2`). d_h(s) = P(s^h = s) for h = 0..H.
#pragma once

#include <vector>

#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"
#include "mdnpg/tabular/scalar.hpp"

namespace mdnpg::tabular {

/// pi(a|s) and log pi(a|s) for all (s, a), index s*A + a.
template <class T>
struct PolicyTable {
  int num_states = 0, num_actions = 0;
  std::vector<T> pi, log_pi;
  MDNPG_HOT const T* pi_row(int s) const {
    return pi.data() + static_cast<std::size_t>(s) * static_cast<std::size_t>(num_actions);
  }
  MDNPG_HOT const T* log_pi_row(int s) const {
    return log_pi.data() + static_cast<std::size_t>(s) * static_cast<std::size_t>(num_actions);
  }
};
template <class T>
PolicyTable<T> policy_table(const SoftmaxPolicy<T>& policy);

/// One diagonal block of a Fisher matrix: `matrix` (m x m, row-major) on parameters `index`.
template <class T>
struct FisherBlock {
  int state = -1;
  std::vector<int> index;
  std::vector<T> matrix;
};

/// A Fisher matrix as a sum of state-local blocks F = sum_s E_s (blocks may overlap for
/// log-linear features; for tabular and product policies they are disjoint, so F is block
/// diagonal over states).
template <class T>
struct BlockFisher {
  int dim = 0;
  bool disjoint = true;
  std::vector<FisherBlock<T>> blocks;
  /// Dense d x d, row-major, index s*A + a for tabular softmax.
  std::vector<T> to_dense() const;
  /// F x.
  std::vector<T> apply(const std::vector<T>& x) const;
};

/// d_h, h = 0..H (H + 1 rows of S): d_0 = rho0, d_{h+1} = d_h P_pi (B2).
template <class T>
std::vector<std::vector<T>> state_distributions(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy);

/// Q_h(s,a) (H x S x A, index (h*S + s)*A + a) and U_h(s) ((H+1) x S, U_H = 0) by backward DP
/// (B3): Q_h = rbar + gamma P U_{h+1}, U_h = sum_a pi Q_h.
template <class T>
struct ValueTables {
  std::vector<T> Q, U;
};
template <class T>
ValueTables<T> value_tables(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy);

/// What `analyze` computes besides the value.
struct AnalysisRequest {
  bool gradient = true;
  bool fisher = true;                    ///< horizon-averaged Fisher (`def fim`)
  bool keep_state_distributions = true;  ///< return d_0..d_H
};

/// Value, gradient, state distributions and horizon-averaged Fisher from one forward pass
/// (d_h) and one backward pass (Q_h, U_h, never stored): 2H sweeps over the transitions.
/// Memory O(H S) for d_h.
template <class T>
struct ExactAnalysis {
  T value{};
  std::vector<T> gradient;                          ///< grad V_H, length d (B4)
  std::vector<std::vector<T>> state_distributions;  ///< d_0..d_H (if requested)
  std::vector<T> average_occupancy;                 ///< c_s = (1/H) sum_{h<H} d_h(s)
  BlockFisher<T> fisher;                            ///< F of `def fim` (if requested)
};
template <class T>
ExactAnalysis<T> analyze(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy, const AnalysisRequest& request = {});

/// V_H(theta) = rho0^T U_0 (B3, eq. `eq: rleq2`).
template <class T>
T value(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy);

/// Exact grad V_H(theta) by the finite-horizon policy-gradient theorem (B4):
///   dV/dtheta = sum_{h<H} gamma^h sum_s d_h(s) sum_a pi(a|s) (Q_h(s,a) - U_h(s)) psi(s,a).
/// Verified by tests/tabular against central differences of `value` and by enumeration.
template <class T>
std::vector<T> policy_gradient(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy);

/// The paper's Fisher matrix, horizon-averaged (eq. `def fim`):
///   F(theta) = E[(1/H) sum_{h<H} psi(s^h,a^h) psi(s^h,a^h)^T]
///            = sum_s c_s Phi_s (diag pi_s - pi_s pi_s^T) Phi_s^T,  c_s = (1/H) sum_{h<H} d_h(s)
/// (B5; the cross terms of eq. `fim 2` vanish). The trajectory FIM of eq. `fim 2` is H F.
template <class T>
BlockFisher<T> fisher_information_horizon_averaged(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy);

/// The discounted Fisher matrix of eq. `discounted FIM` (infinite horizon, as written there):
///   F_disc(theta) = E[sum_{h>=0} gamma^h psi_h psi_h^T] = sum_s e_s Phi_s (diag pi - pi pi^T) Phi_s^T,
/// e_s = sum_{h>=0} gamma^h P(s^h = s), the dynamics continued past H. The series is summed
/// until the tail gamma^N/(1-gamma) is below `tail_tolerance`; needs gamma < 1.
/// Note: it equals (1/(1-gamma)) E_{s~d_rho, a~pi}[psi psi^T] with the normalised visitation
/// d_rho = (1-gamma) e; see `discounted_state_visitation`.
template <class T>
BlockFisher<T> fisher_information_discounted(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy,
                                             double tail_tolerance = 1e-13);
/// d_rho(s) = (1-gamma) sum_{h>=0} gamma^h P(s^h = s) (the normalised discounted visitation of
/// eq. `discounted FIM`), summed to the same tail tolerance.
template <class T>
std::vector<T> discounted_state_visitation(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy,
                                           double tail_tolerance = 1e-13);

/// Exact trajectory KL(p(.|theta_p) || p(.|theta_q)) = sum_{h<H} sum_s d_h^p(s) KL(pi_p(.|s) || pi_q(.|s)) (B9).
template <class T>
T trajectory_kl(const TabularMdp& mdp, const SoftmaxPolicy<T>& p, const SoftmaxPolicy<T>& q);

/// Exact moment E_{tau ~ p(.|theta)}[omega^k] of the importance weight
///   omega = omega(tau | theta_other, theta) = p(tau|theta_other) / p(tau|theta)
/// (eq. `eq important sampling` with theta_other = theta^{t-1}, theta = theta^t):
///   = rho0^T M_k^H 1,  M_k(s'|s) = sum_a pi_other(a|s)^k / pi(a|s)^{k-1} P(s'|s,a)   (B7),
/// the ratio taken in log space. k = 1 gives 1; Var(omega) = moment(2) - 1.
template <class T>
T importance_weight_moment(const TabularMdp& mdp, const SoftmaxPolicy<T>& sampling_theta,
                           const SoftmaxPolicy<T>& theta_other, double k);

/// Exact mean and second moment of the REINFORCE estimator of eq. `eq: grad2`,
///   g(tau|theta) = [sum_{h<H} psi(s^h,a^h)] (R(tau) - b),  tau ~ p(.|theta), constant b,
/// by the moment DP of B8 (per state: E[1{s_h=s} R_h^j], E[1{s_h=s} S_h R_h^j] and
/// E[1{s_h=s} ||S_h||^2 R_h^j], j = 0,1,2). Memory O(S d): refused (InvalidInput) above
/// `kMaxReinforceStateParams` = S*d.
template <class T>
struct ReinforceMoments {
  std::vector<T> mean;  ///< E[g] (= grad V_H for any b)
  T second_moment{};    ///< E||g||^2
  T variance{};         ///< E||g - E g||^2 = E||g||^2 - ||E g||^2 (Assumption `assumption 3`)
};
inline constexpr long long kMaxReinforceStateParams = 50'000'000;
template <class T>
ReinforceMoments<T> reinforce_moments(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy, double baseline);

/// A weighted score-product moment under tau ~ p(.|theta) (the cross moments of NOTATION.md B8):
///   E_{tau ~ p(.|theta)}[ omega_x(tau)^k (R(tau) - b)^2 S_A(tau) . S_B(tau) ],
///   omega_x = p(tau|theta_x) / p(tau|theta) = prod_h pi_x(a^h|s^h)/pi(a^h|s^h),
///   S_A = sum_h grad log pi_A(a^h|s^h), S_B likewise (theta_A, theta_B of one parametrisation).
/// With A = B = theta, k = 0 it is E||g||^2 of REINFORCE; with A = theta^{t+1} = theta, B = x =
/// theta^t and k = 1 it is E[omega g_new . g_old]; with A = B = x = theta^t, k = 2,
/// E[omega^2 ||g_old||^2]: the conditional moments of the momentum estimator. Moment DP over
/// (E[1 R^j], E[1 S_A R^j], E[1 S_B R^j], E[1 S_A.S_B R^j]) per state, weights pi(a|s) (pi_x/pi)^k.
/// Memory O(S d), refused above kMaxReinforceStateParams.
template <class T>
T score_product_moment(const TabularMdp& mdp, const SoftmaxPolicy<T>& theta, const SoftmaxPolicy<T>& theta_A,
                       const SoftmaxPolicy<T>& theta_B, const SoftmaxPolicy<T>& theta_x, double k, double baseline);

/// Exact Hessian of V_H (d x d, row-major): forward-mode dual numbers through
/// `policy_gradient`, one column per parameter (no finite-difference step). Cost d gradients.
template <class T>
std::vector<T> value_hessian(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy);

#define MDNPG_EXACT_DECLARE(T, EXTERN)                                                                              \
  EXTERN template PolicyTable<T> policy_table(const SoftmaxPolicy<T>&);                                             \
  EXTERN template struct BlockFisher<T>;                                                                            \
  EXTERN template std::vector<std::vector<T>> state_distributions(const TabularMdp&, const SoftmaxPolicy<T>&);      \
  EXTERN template ValueTables<T> value_tables(const TabularMdp&, const SoftmaxPolicy<T>&);                          \
  EXTERN template ExactAnalysis<T> analyze(const TabularMdp&, const SoftmaxPolicy<T>&, const AnalysisRequest&);     \
  EXTERN template T value(const TabularMdp&, const SoftmaxPolicy<T>&);                                              \
  EXTERN template std::vector<T> policy_gradient(const TabularMdp&, const SoftmaxPolicy<T>&);                       \
  EXTERN template BlockFisher<T> fisher_information_horizon_averaged(const TabularMdp&, const SoftmaxPolicy<T>&);   \
  EXTERN template BlockFisher<T> fisher_information_discounted(const TabularMdp&, const SoftmaxPolicy<T>&, double); \
  EXTERN template std::vector<T> discounted_state_visitation(const TabularMdp&, const SoftmaxPolicy<T>&, double);   \
  EXTERN template T trajectory_kl(const TabularMdp&, const SoftmaxPolicy<T>&, const SoftmaxPolicy<T>&);             \
  EXTERN template T importance_weight_moment(const TabularMdp&, const SoftmaxPolicy<T>&, const SoftmaxPolicy<T>&,   \
                                             double);                                                               \
  EXTERN template ReinforceMoments<T> reinforce_moments(const TabularMdp&, const SoftmaxPolicy<T>&, double);        \
  EXTERN template T score_product_moment(const TabularMdp&, const SoftmaxPolicy<T>&, const SoftmaxPolicy<T>&,       \
                                         const SoftmaxPolicy<T>&, const SoftmaxPolicy<T>&, double, double);

MDNPG_EXACT_DECLARE(double, extern)
MDNPG_EXACT_DECLARE(long double, extern)
MDNPG_EXACT_DECLARE(Quad, extern)
extern template std::vector<double> value_hessian(const TabularMdp&, const SoftmaxPolicy<double>&);
extern template std::vector<long double> value_hessian(const TabularMdp&, const SoftmaxPolicy<long double>&);
extern template std::vector<Quad> value_hessian(const TabularMdp&, const SoftmaxPolicy<Quad>&);

}  // namespace mdnpg::tabular
