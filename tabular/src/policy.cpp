#include "mdnpg/tabular/policy.hpp"

#include <cmath>

#include "mdnpg/tabular/detail/policy_impl.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::tabular {

std::shared_ptr<const SoftmaxParametrization> SoftmaxParametrization::tabular(int S, int A) {
  if (S < 1) throw InvalidInput("policy", "num_states", "", std::to_string(S), ">= 1");
  if (A < 1) throw InvalidInput("policy", "num_actions", "", std::to_string(A), ">= 1");
  auto p = std::make_shared<SoftmaxParametrization>();
  p->kind_ = PolicyKind::TabularSoftmax;
  p->S_ = S;
  p->A_ = A;
  p->d_ = S * A;
  p->support_offset_.resize(static_cast<std::size_t>(S) + 1);
  for (int s = 0; s <= S; ++s) p->support_offset_[static_cast<std::size_t>(s)] = s * A;
  p->support_.resize(static_cast<std::size_t>(S * A));
  for (int i = 0; i < S * A; ++i) p->support_[static_cast<std::size_t>(i)] = i;
  p->features_.assign(static_cast<std::size_t>(S) * static_cast<std::size_t>(A * A), 0.0);
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a)
      p->features_[static_cast<std::size_t>(s) * static_cast<std::size_t>(A * A) +
                   static_cast<std::size_t>(a * A + a)] = 1.0;
  p->blocks_ = {{0, S * A}};
  p->action_sizes_ = {A};
  return p;
}

std::shared_ptr<const SoftmaxParametrization> SoftmaxParametrization::product(int S, std::vector<int> action_sizes) {
  if (S < 1) throw InvalidInput("policy", "num_states", "", std::to_string(S), ">= 1");
  if (action_sizes.empty()) throw InvalidInput("policy", "action_sizes", "", "empty", "at least one agent");
  long long A = 1;
  int sumA = 0;
  for (std::size_t j = 0; j < action_sizes.size(); ++j) {
    if (action_sizes[j] < 1)
      throw InvalidInput("policy", "action_sizes", format_index({static_cast<long long>(j)}),
                         std::to_string(action_sizes[j]), ">= 1");
    A *= action_sizes[j];
    sumA += action_sizes[j];
    if (A > (1 << 20))
      throw InvalidInput("policy", "action_sizes", "", "joint action count " + std::to_string(A), "prod_j A_j <= 2^20");
  }
  auto p = std::make_shared<SoftmaxParametrization>();
  p->kind_ = PolicyKind::ProductSoftmax;
  p->S_ = S;
  p->A_ = static_cast<int>(A);
  p->d_ = S * sumA;
  p->action_sizes_ = action_sizes;
  int off = 0;
  for (int Aj : action_sizes) {
    p->blocks_.push_back({off, S * Aj});
    off += S * Aj;
  }
  p->support_offset_.resize(static_cast<std::size_t>(S) + 1);
  p->features_.assign(static_cast<std::size_t>(S) * static_cast<std::size_t>(sumA) * static_cast<std::size_t>(A), 0.0);
  const std::size_t n = action_sizes.size();
  for (int s = 0; s < S; ++s) {
    p->support_offset_[static_cast<std::size_t>(s)] = s * sumA;
    int local = 0;
    for (std::size_t j = 0; j < n; ++j)
      for (int aj = 0; aj < action_sizes[j]; ++aj, ++local)
        p->support_.push_back(p->blocks_[j].offset + s * action_sizes[j] + aj);
    // Column a of Phi_s has a 1 at local position (sum_{k<j} A_k + a_j) for each agent j.
    for (int a = 0; a < p->A_; ++a) {
      int rest = a, base = sumA;
      for (std::size_t jj = n; jj-- > 0;) {
        const int aj = rest % action_sizes[jj];
        rest /= action_sizes[jj];
        base -= action_sizes[jj];
        p->features_[static_cast<std::size_t>(s) * static_cast<std::size_t>(sumA) * static_cast<std::size_t>(p->A_) +
                     static_cast<std::size_t>(a) * static_cast<std::size_t>(sumA) +
                     static_cast<std::size_t>(base + aj)] = 1.0;
      }
    }
  }
  p->support_offset_[static_cast<std::size_t>(S)] = S * sumA;
  return p;
}

std::shared_ptr<const SoftmaxParametrization> SoftmaxParametrization::log_linear(int S, int A, int k,
                                                                                 const std::vector<double>& features) {
  if (S < 1) throw InvalidInput("policy", "num_states", "", std::to_string(S), ">= 1");
  if (A < 1) throw InvalidInput("policy", "num_actions", "", std::to_string(A), ">= 1");
  if (k < 1) throw InvalidInput("policy", "num_features", "", std::to_string(k), ">= 1");
  const std::size_t need = static_cast<std::size_t>(S) * static_cast<std::size_t>(A) * static_cast<std::size_t>(k);
  if (features.size() != need)
    throw InvalidInput("policy", "features", "", std::to_string(features.size()) + " numbers",
                       "S*A*k = " + std::to_string(need));
  for (std::size_t i = 0; i < features.size(); ++i)
    if (!std::isfinite(features[i]))
      throw InvalidInput("policy", "features", format_index({static_cast<long long>(i)}), format_value(features[i]),
                         "finite");
  auto p = std::make_shared<SoftmaxParametrization>();
  p->kind_ = PolicyKind::LogLinearSoftmax;
  p->S_ = S;
  p->A_ = A;
  p->d_ = k;
  p->blocks_ = {{0, k}};
  p->action_sizes_ = {A};
  p->support_offset_.resize(static_cast<std::size_t>(S) + 1);
  for (int s = 0; s <= S; ++s) p->support_offset_[static_cast<std::size_t>(s)] = s * k;
  for (int s = 0; s < S; ++s)
    for (int i = 0; i < k; ++i) p->support_.push_back(i);
  p->features_.resize(need);
  // Input index (s*A + a)*k + i  ->  per-state column-major (a*k + i): the same order.
  p->features_ = features;
  return p;
}

std::shared_ptr<const SoftmaxParametrization> SoftmaxParametrization::local_product(
    const std::vector<int>& local_states, int num_actions) {
  if (local_states.empty()) throw InvalidInput("policy", "local_states", "", "empty", "at least one agent");
  long long total = 0;
  for (std::size_t j = 0; j < local_states.size(); ++j) {
    if (local_states[j] < 1)
      throw InvalidInput("policy", "local_states", format_index({static_cast<long long>(j)}),
                         std::to_string(local_states[j]), ">= 1");
    total += local_states[j];
  }
  if (total * num_actions > (1LL << 30))
    throw InvalidInput("policy", "local_states", "", std::to_string(total) + " local states", "sum_j S_j * A <= 2^30");
  auto base = tabular(static_cast<int>(total), num_actions);
  auto p = std::make_shared<SoftmaxParametrization>(*base);
  p->blocks_.clear();
  int off = 0;
  for (int Sj : local_states) {
    p->blocks_.push_back({off * num_actions, Sj * num_actions});
    off += Sj;
  }
  p->action_sizes_.assign(local_states.size(), num_actions);
  p->local_product_ = true;
  return p;
}

std::string SoftmaxParametrization::describe() const {
  switch (kind_) {
    case PolicyKind::TabularSoftmax:
      if (local_product_)
        return "local-observation product softmax (n=" + std::to_string(blocks_.size()) +
               " agents, sum_j S_j=" + std::to_string(S_) + ", A=" + std::to_string(A_) + ")";
      return "tabular softmax (S=" + std::to_string(S_) + ", A=" + std::to_string(A_) + ")";
    case PolicyKind::ProductSoftmax: {
      std::string s = "product softmax (S=" + std::to_string(S_) + ", A_j=";
      for (std::size_t j = 0; j < action_sizes_.size(); ++j) s += (j ? "x" : "") + std::to_string(action_sizes_[j]);
      return s + ")";
    }
    case PolicyKind::LogLinearSoftmax:
      return "log-linear softmax (S=" + std::to_string(S_) + ", A=" + std::to_string(A_) + ", k=" + std::to_string(d_) +
             ")";
  }
  return "softmax";
}

template class SoftmaxPolicy<double>;
template class SoftmaxPolicy<long double>;
template class SoftmaxPolicy<Quad>;
template class SoftmaxPolicy<Dual<double>>;
template class SoftmaxPolicy<Dual<long double>>;
template class SoftmaxPolicy<Dual<Quad>>;
template SoftmaxPolicy<double> tabular_softmax(int, int, std::vector<double>);
template SoftmaxPolicy<long double> tabular_softmax(int, int, std::vector<long double>);
template SoftmaxPolicy<Quad> tabular_softmax(int, int, std::vector<Quad>);

}  // namespace mdnpg::tabular
