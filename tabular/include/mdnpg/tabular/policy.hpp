// Softmax policies (paper §1, §2: tabular softmax, the product policy of collaborative RL
// eq. `eq: pi1`, and log-linear softmax on features). All three are one family:
//   pi_theta(a|s) = exp(theta . phi(s,a)) / sum_b exp(theta . phi(s,b)),
// with phi(s,a) = e_{s,a} (tabular), phi(s,a) = concat_j e_{s,a_j} in agent j's block (product:
// the product of per-agent softmaxes is exactly a softmax with additive logits, because the
// normaliser factorises), or user features. Everything a proof uses is state-local: the score
//   psi(s,a) = grad log pi(a|s) = phi(s,a) - sum_b pi(b|s) phi(s,b)           (NOTATION.md B1)
// and the Hessian of log pi(a|s) = -Cov_{b~pi(.|s)}[phi(s,b)] (the same for every a) live on the
// parameters I(s) that state s touches, so each is a small |I(s)| x A object.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace mdnpg::tabular {

/// Which member of the family a parametrisation is (for messages, fast paths and the
/// block structure of the Fisher matrix).
enum class PolicyKind { TabularSoftmax, ProductSoftmax, LogLinearSoftmax };

/// A contiguous range of theta owned by one agent j (theta_[j] in eq. `eq: pi1`).
struct ParamBlock {
  int offset = 0;
  int size = 0;
};

/// The feature structure phi of a softmax policy: model data, in double, shared by every policy
/// (theta) of one parametrisation.
///
/// theta layouts (NOTATION.md):
///  - tabular: theta[s*A + a];
///  - product with action sizes A_1..A_n (joint action a = (a_1, ..., a_n) in row-major order,
///    agent 1 most significant): theta = [theta_[1]; ...; theta_[n]], theta_[j][s*A_j + a_j];
///  - log-linear: theta in R^k, phi(s,a) given.
class SoftmaxParametrization {
 public:
  static std::shared_ptr<const SoftmaxParametrization> tabular(int num_states, int num_actions);
  static std::shared_ptr<const SoftmaxParametrization> product(int num_states, std::vector<int> action_sizes);
  /// The local-observation product policy of a factored collaborative model (factored.hpp):
  /// pi(a|s) = prod_j pi_j(a_j|s_j), agent j seeing only its own state s_j in 0..local_states[j),
  /// every agent with A actions. Its theta is the tabular softmax over the sum_j S_j local states
  /// (local state s_j of agent j is "state" offset_j + s_j, offset_j = sum_{k<j} S_k):
  /// theta[(offset_j + s_j) * A + a_j], one agent block per agent. Kind TabularSoftmax (its
  /// score, Fisher blocks and preconditioner are those of that tabular softmax).
  static std::shared_ptr<const SoftmaxParametrization> local_product(const std::vector<int>& local_states,
                                                                     int num_actions);
  /// features: S*A*k numbers, phi(s,a)_i at index (s*A + a)*k + i; all finite (checked).
  static std::shared_ptr<const SoftmaxParametrization> log_linear(int num_states, int num_actions, int num_features,
                                                                  const std::vector<double>& features);

  PolicyKind kind() const { return kind_; }
  int num_states() const { return S_; }
  int num_actions() const { return A_; }
  int num_params() const { return d_; }
  /// I(s): the sorted parameter indices that state s touches.
  std::span<const int> support(int s) const {
    return {support_.data() + support_offset_[s],
            static_cast<std::size_t>(support_offset_[s + 1] - support_offset_[s])};
  }
  /// Phi_s: |I(s)| x A, column-major (column a is phi(s,a) restricted to I(s)).
  std::span<const double> local_features(int s) const {
    const auto m = static_cast<std::size_t>(support_offset_[s + 1] - support_offset_[s]);
    return {features_.data() + static_cast<std::size_t>(support_offset_[s]) * static_cast<std::size_t>(A_),
            m * static_cast<std::size_t>(A_)};
  }
  /// Per-agent parameter blocks (product policy); one block [0, d) otherwise.
  const std::vector<ParamBlock>& agent_blocks() const { return blocks_; }
  /// Per-agent action sizes (product policy); {A} otherwise.
  const std::vector<int>& action_sizes() const { return action_sizes_; }
  /// True when the supports I(s) are pairwise disjoint (tabular, product): the Fisher matrix is
  /// then block diagonal over states.
  bool disjoint_supports() const { return kind_ != PolicyKind::LogLinearSoftmax; }
  std::string describe() const;

 private:
  PolicyKind kind_ = PolicyKind::TabularSoftmax;
  int S_ = 0, A_ = 0, d_ = 0;
  std::vector<int> support_offset_;  // S + 1
  std::vector<int> support_;
  std::vector<double> features_;  // per state |I(s)| x A column-major, concatenated
  std::vector<ParamBlock> blocks_;
  std::vector<int> action_sizes_;
  bool local_product_ = false;
};

/// A softmax policy pi_theta: a parametrisation plus theta, in scalar type T.
template <class T>
class SoftmaxPolicy {
 public:
  SoftmaxPolicy(std::shared_ptr<const SoftmaxParametrization> param, std::vector<T> theta);

  const SoftmaxParametrization& parametrization() const { return *param_; }
  const std::shared_ptr<const SoftmaxParametrization>& parametrization_ptr() const { return param_; }
  const std::vector<T>& theta() const { return theta_; }
  int num_states() const { return param_->num_states(); }
  int num_actions() const { return param_->num_actions(); }
  int num_params() const { return param_->num_params(); }

  /// log pi(.|s) into out[0..A): logits minus their log-sum-exp (max subtracted first, so
  /// logits of 1e3 or more neither overflow nor lose the probabilities).
  void log_probabilities(int s, T* out) const;
  /// pi(.|s) into out[0..A), exp of log_probabilities.
  void probabilities(int s, T* out) const;
  /// Local score psi(s,a) on I(s): out[0..|I(s)|) = Phi_s (e_a - pi_s); `pi` = pi(.|s).
  void local_score(int s, int a, const T* pi, T* out) const;
  /// Local Hessian of log pi(a|s) (any a) on I(s) x I(s), row-major:
  /// -Phi_s (diag pi_s - pi_s pi_s^T) Phi_s^T.
  void local_log_prob_hessian(int s, const T* pi, T* out) const;
  /// Dense gradient of log pi(a|s) (length d); for tests and small models.
  std::vector<T> score(int s, int a) const;

 private:
  std::shared_ptr<const SoftmaxParametrization> param_;
  std::vector<T> theta_;
};

/// The tabular softmax policy with theta[s*A + a] (validated: size S*A, finite).
template <class T>
SoftmaxPolicy<T> tabular_softmax(int num_states, int num_actions, std::vector<T> theta);

}  // namespace mdnpg::tabular
