#include "mdnpg/tabular/enumeration.hpp"

#include <cmath>
#include <limits>

#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::tabular {
namespace {

using detail::uz;

template <class T>
class Enumerator {
 public:
  Enumerator(const TabularMdp& mdp, const SoftmaxPolicy<T>& pol, const EnumerationRequest& req,
             const SoftmaxPolicy<T>* other, EnumeratedQuantities<T>& out)
      : mdp_(mdp),
        pol_(pol),
        req_(req),
        other_(other),
        out_(out),
        S_(mdp.num_states()),
        A_(mdp.num_actions()),
        H_(mdp.horizon()),
        d_(uz(pol.num_params())) {
    // Dense scores and log-probabilities, computed once per (s, a) from the policy itself.
    logp_.resize(uz(S_) * uz(A_));
    logq_.resize(logp_.size());
    score_.resize(logp_.size());
    for (int s = 0; s < S_; ++s) {
      pol.log_probabilities(s, logp_.data() + uz(s) * uz(A_));
      if (other_) other_->log_probabilities(s, logq_.data() + uz(s) * uz(A_));
      for (int a = 0; a < A_; ++a) score_[uz(s) * uz(A_) + uz(a)] = pol.score(s, a);
    }
    if (req_.hessian) {
      // Hess log pi(a|s), dense, the same for every a (depends on s only).
      hess_.resize(uz(S_));
      std::vector<T> pi(uz(A_));
      for (int s = 0; s < S_; ++s) {
        pol.probabilities(s, pi.data());
        const auto I = pol.parametrization().support(s);
        std::vector<T> loc(I.size() * I.size());
        pol.local_log_prob_hessian(s, pi.data(), loc.data());
        hess_[uz(s)].assign(d_ * d_, T(0.0));
        for (std::size_t i = 0; i < I.size(); ++i)
          for (std::size_t j = 0; j < I.size(); ++j) hess_[uz(s)][uz(I[i]) * d_ + uz(I[j])] += loc[i * I.size() + j];
      }
    }
    states_.resize(uz(H_) + 1);
    actions_.resize(uz(H_));
  }

  void run() {
    out_.state_distributions.assign(uz(H_) + 1, std::vector<T>(uz(S_), T(0.0)));
    out_.reinforce_mean.assign(d_, T(0.0));
    out_.fisher_horizon_averaged.assign(d_ * d_, T(0.0));
    out_.fisher_trajectory.assign(d_ * d_, T(0.0));
    out_.omega_moments.assign(req_.omega_powers.size(), T(0.0));
    if (req_.hessian) out_.hessian.assign(d_ * d_, T(0.0));
    for (int s = 0; s < S_; ++s) {
      const double p0 = mdp_.initial_distribution()[uz(s)];
      if (p0 == 0.0) continue;
      states_[0] = s;
      descend(0, T(p0), T(0.0), T(0.0), T(0.0));
    }
  }

 private:
  // prob = p(prefix), ret = discounted return so far, lp/lq = log pi products so far.
  void descend(int h, const T& prob, const T& ret, const T& lp, const T& lq) {
    if (h == H_) {
      leaf(prob, ret, lp, lq);
      return;
    }
    const int s = states_[uz(h)];
    using std::exp;
    T disc(1.0);
    for (int k = 0; k < h; ++k) disc *= T(mdp_.gamma());
    for (int a = 0; a < A_; ++a) {
      const T lpa = logp_[uz(s) * uz(A_) + uz(a)];
      const T pa = exp(lpa);
      actions_[uz(h)] = a;
      for (auto k = mdp_.row_begin(s, a); k < mdp_.row_end(s, a); ++k) {
        states_[uz(h) + 1] = mdp_.next_state(k);
        descend(h + 1, prob * pa * T(mdp_.probability(k)), ret + disc * T(mdp_.reward(k)), lp + lpa,
                other_ ? lq + logq_[uz(s) * uz(A_) + uz(a)] : lq);
      }
    }
  }

  void leaf(const T& prob, const T& R, const T& lp, const T& lq) {
    if (++out_.trajectories > req_.max_trajectories)
      throw InvalidInput("enumeration", "trajectories", "", "> " + std::to_string(req_.max_trajectories),
                         "at most max_trajectories (the model is too large to enumerate)");
    using std::exp;
    out_.total_probability += prob;
    out_.value += prob * R;
    for (int h = 0; h <= H_; ++h) out_.state_distributions[uz(h)][uz(states_[uz(h)])] += prob;
    std::vector<T> Ssum(d_, T(0.0));
    for (int h = 0; h < H_; ++h) {
      const auto& psi = score_[uz(states_[uz(h)]) * uz(A_) + uz(actions_[uz(h)])];
      for (std::size_t i = 0; i < d_; ++i) Ssum[i] += psi[i];
      const T w = prob / T(static_cast<double>(H_));
      for (std::size_t i = 0; i < d_; ++i)
        if (psi[i] != T(0.0))
          for (std::size_t j = 0; j < d_; ++j) out_.fisher_horizon_averaged[i * d_ + j] += w * psi[i] * psi[j];
    }
    const T Rb = R - T(req_.baseline);
    T n2(0.0);
    for (std::size_t i = 0; i < d_; ++i) {
      out_.reinforce_mean[i] += prob * Ssum[i] * Rb;
      n2 += Ssum[i] * Ssum[i];
      for (std::size_t j = 0; j < d_; ++j) out_.fisher_trajectory[i * d_ + j] += prob * Ssum[i] * Ssum[j];
    }
    out_.reinforce_second_moment += prob * n2 * Rb * Rb;
    if (other_) {
      const T log_omega = lq - lp;  // omega(tau | other, theta) = p(tau|other) / p(tau|theta)
      for (std::size_t k = 0; k < req_.omega_powers.size(); ++k)
        out_.omega_moments[k] += prob * exp(T(req_.omega_powers[k]) * log_omega);
      out_.kl_to_other += prob * (lp - lq);
    }
    if (req_.hessian) {
      for (int h = 0; h < H_; ++h) {
        const auto& Hs = hess_[uz(states_[uz(h)])];
        for (std::size_t i = 0; i < d_ * d_; ++i) out_.hessian[i] += prob * R * Hs[i];
      }
      for (std::size_t i = 0; i < d_; ++i)
        for (std::size_t j = 0; j < d_; ++j) out_.hessian[i * d_ + j] += prob * R * Ssum[i] * Ssum[j];
    }
  }

  const TabularMdp& mdp_;
  const SoftmaxPolicy<T>& pol_;
  const EnumerationRequest& req_;
  const SoftmaxPolicy<T>* other_;
  EnumeratedQuantities<T>& out_;
  int S_, A_, H_;
  std::size_t d_;
  std::vector<T> logp_, logq_;
  std::vector<std::vector<T>> score_;
  std::vector<std::vector<T>> hess_;
  std::vector<int> states_, actions_;
};

}  // namespace

void for_each_trajectory(const TabularMdp& mdp, const SoftmaxPolicy<double>& policy,
                         const std::function<void(const TrajectoryVisit&)>& f, long long max_trajectories) {
  if (policy.num_states() != mdp.num_states() || policy.num_actions() != mdp.num_actions())
    throw InvalidInput("enumeration", "policy", "", policy.parametrization().describe(), "the model's S and A");
  const int S = mdp.num_states(), A = mdp.num_actions(), H = mdp.horizon();
  std::vector<double> pi(uz(S) * uz(A));
  for (int s = 0; s < S; ++s) policy.probabilities(s, pi.data() + uz(s) * uz(A));
  std::vector<int> states(uz(H) + 1), actions(uz(H));
  std::vector<double> rewards(uz(H));
  long long count = 0;
  std::function<void(int, double)> rec = [&](int h, double prob) {
    if (h == H) {
      if (++count > max_trajectories)
        throw InvalidInput("enumeration", "trajectories", "", "> " + std::to_string(max_trajectories),
                           "at most max_trajectories (the model is too large to enumerate)");
      f(TrajectoryVisit{prob, states, actions, rewards});
      return;
    }
    const int s = states[uz(h)];
    for (int a = 0; a < A; ++a) {
      const double pa = pi[uz(s) * uz(A) + uz(a)];
      if (pa == 0.0) continue;
      actions[uz(h)] = a;
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k) {
        states[uz(h) + 1] = mdp.next_state(k);
        rewards[uz(h)] = mdp.reward(k);
        rec(h + 1, prob * pa * mdp.probability(k));
      }
    }
  };
  for (int s = 0; s < S; ++s) {
    const double p0 = mdp.initial_distribution()[uz(s)];
    if (p0 == 0.0) continue;
    states[0] = s;
    rec(0, p0);
  }
}

long long trajectory_count_bound(const TabularMdp& mdp) {
  long double c = mdp.num_states();
  for (int h = 0; h < mdp.horizon(); ++h) c *= static_cast<long double>(mdp.num_states()) * mdp.num_actions();
  return c > static_cast<long double>(std::numeric_limits<long long>::max()) ? std::numeric_limits<long long>::max()
                                                                             : static_cast<long long>(c);
}

template <class T>
EnumeratedQuantities<T> enumerate_trajectories(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy,
                                               const EnumerationRequest& request, const SoftmaxPolicy<T>* other) {
  if (policy.num_states() != mdp.num_states() || policy.num_actions() != mdp.num_actions())
    throw InvalidInput("enumeration", "policy", "", policy.parametrization().describe(), "the model's S and A");
  if (other && (other->num_params() != policy.num_params()))
    throw InvalidInput("enumeration", "other policy", "", other->parametrization().describe(),
                       "the same parametrisation as the sampling policy");
  EnumeratedQuantities<T> out;
  Enumerator<T> e(mdp, policy, request, other, out);
  e.run();
  return out;
}

template EnumeratedQuantities<double> enumerate_trajectories(const TabularMdp&, const SoftmaxPolicy<double>&,
                                                             const EnumerationRequest&, const SoftmaxPolicy<double>*);
template EnumeratedQuantities<long double> enumerate_trajectories(const TabularMdp&, const SoftmaxPolicy<long double>&,
                                                                  const EnumerationRequest&,
                                                                  const SoftmaxPolicy<long double>*);
template EnumeratedQuantities<Quad> enumerate_trajectories(const TabularMdp&, const SoftmaxPolicy<Quad>&,
                                                           const EnumerationRequest&, const SoftmaxPolicy<Quad>*);

}  // namespace mdnpg::tabular
