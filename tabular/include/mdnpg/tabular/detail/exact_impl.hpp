// Definitions of the exact calculus (exact.hpp); included by the instantiation units only.
#pragma once

#include <cmath>
#include <string>

#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/memory.hpp"

namespace mdnpg::tabular {
namespace detail {

template <class T>
std::vector<T> gamma_powers(double gamma, int H) {
  std::vector<T> g(uz(H) + 1);
  g[0] = T(1.0);
  for (int h = 0; h < H; ++h) g[uz(h) + 1] = g[uz(h)] * T(gamma);
  return g;
}

/// d_{h+1} = d_h P_pi (one sweep over the transitions).
template <class T>
void propagate(const TabularMdp& mdp, const PolicyTable<T>& tab, const std::vector<T>& d, std::vector<T>& out) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  std::fill(out.begin(), out.end(), T(0.0));
  for (int s = 0; s < S; ++s) {
    const T ds = d[uz(s)];
    if (ds == T(0.0)) continue;
    const T* pi = tab.pi_row(s);
    for (int a = 0; a < A; ++a) {
      const T w = ds * pi[a];
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
        out[uz(mdp.next_state(k))] += w * T(mdp.probability(k));
    }
  }
}

template <class T>
std::vector<T> initial(const TabularMdp& mdp) {
  std::vector<T> d(uz(mdp.num_states()));
  for (std::size_t s = 0; s < d.size(); ++s) d[s] = T(mdp.initial_distribution()[s]);
  return d;
}

template <class T>
void check_policy_fits(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  if (policy.num_states() != mdp.num_states())
    throw InvalidInput("policy", "num_states", "", std::to_string(policy.num_states()),
                       "equal to the model's num_states = " + std::to_string(mdp.num_states()));
  if (policy.num_actions() != mdp.num_actions())
    throw InvalidInput("policy", "num_actions", "", std::to_string(policy.num_actions()),
                       "equal to the model's num_actions = " + std::to_string(mdp.num_actions()));
}

/// Adds c * Phi_s (diag pi - pi pi^T) Phi_s^T as the block of state s.
template <class T>
FisherBlock<T> fisher_block(const SoftmaxPolicy<T>& policy, int s, const T* pi, const T& c) {
  const auto I = policy.parametrization().support(s);
  FisherBlock<T> b;
  b.state = s;
  b.index.assign(I.begin(), I.end());
  b.matrix.resize(I.size() * I.size());
  policy.local_log_prob_hessian(s, pi, b.matrix.data());
  for (auto& x : b.matrix) x = -(x * c);
  return b;
}

template <class T>
BlockFisher<T> fisher_from_weights(const SoftmaxPolicy<T>& policy, const PolicyTable<T>& tab, const std::vector<T>& c) {
  BlockFisher<T> F;
  F.dim = policy.num_params();
  F.disjoint = policy.parametrization().disjoint_supports();
  F.blocks.reserve(c.size());
  for (int s = 0; s < policy.num_states(); ++s) F.blocks.push_back(fisher_block(policy, s, tab.pi_row(s), c[uz(s)]));
  return F;
}

/// Sum over h >= 0 of gamma^h d_h (the dynamics continued past H) to a tail tolerance.
template <class T>
std::vector<T> discounted_occupancy(const TabularMdp& mdp, const PolicyTable<T>& tab, double tail_tolerance) {
  const double g = mdp.gamma();
  if (!(g < 1.0))
    throw InvalidInput(mdp.name(), "gamma", "", format_value(g),
                       "gamma < 1 for the infinite-horizon discounted quantities");
  if (!(tail_tolerance > 0.0))
    throw InvalidInput("discounted", "tail_tolerance", "", format_value(tail_tolerance), "> 0");
  std::vector<T> d = initial<T>(mdp), next(d.size()), e(d.size(), T(0.0));
  T gp(1.0);
  double tail = 1.0 / (1.0 - g);  // sum_{h>=N} gamma^h with N = 0, for distributions of mass 1
  for (long long h = 0; tail >= tail_tolerance; ++h) {
    for (std::size_t s = 0; s < d.size(); ++s) e[s] += gp * d[s];
    propagate(mdp, tab, d, next);
    std::swap(d, next);
    gp *= T(g);
    tail *= g;
    if (h > 100'000'000) break;
  }
  return e;
}

}  // namespace detail

template <class T>
PolicyTable<T> policy_table(const SoftmaxPolicy<T>& policy) {
  PolicyTable<T> t;
  t.num_states = policy.num_states();
  t.num_actions = policy.num_actions();
  const std::size_t A = detail::uz(t.num_actions);
  t.pi.resize(detail::uz(t.num_states) * A);
  t.log_pi.resize(t.pi.size());
  using std::exp;
  for (int s = 0; s < t.num_states; ++s) {
    T* lp = t.log_pi.data() + detail::uz(s) * A;
    policy.log_probabilities(s, lp);
    for (std::size_t a = 0; a < A; ++a) t.pi[detail::uz(s) * A + a] = exp(lp[a]);
  }
  return t;
}

template <class T>
std::vector<T> BlockFisher<T>::to_dense() const {
  require_memory("dense Fisher matrix", static_cast<double>(dim) * dim * sizeof(T),
                 "d^2 entries, d = " + std::to_string(dim));
  const std::size_t d = detail::uz(dim);
  std::vector<T> F(d * d, T(0.0));
  for (const auto& b : blocks) {
    const std::size_t m = b.index.size();
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j) F[detail::uz(b.index[i]) * d + detail::uz(b.index[j])] += b.matrix[i * m + j];
  }
  return F;
}

template <class T>
std::vector<T> BlockFisher<T>::apply(const std::vector<T>& x) const {
  std::vector<T> y(detail::uz(dim), T(0.0));
  for (const auto& b : blocks) {
    const std::size_t m = b.index.size();
    for (std::size_t i = 0; i < m; ++i) {
      T acc(0.0);
      for (std::size_t j = 0; j < m; ++j) acc += b.matrix[i * m + j] * x[detail::uz(b.index[j])];
      y[detail::uz(b.index[i])] += acc;
    }
  }
  return y;
}

template <class T>
std::vector<std::vector<T>> state_distributions(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  detail::check_policy_fits(mdp, policy);
  const auto tab = policy_table(policy);
  require_memory(mdp.name(), (mdp.horizon() + 1.0) * mdp.num_states() * sizeof(T),
                 "(H + 1) x S state distributions, H = " + std::to_string(mdp.horizon()) +
                     ", S = " + std::to_string(mdp.num_states()));
  std::vector<std::vector<T>> d(detail::uz(mdp.horizon()) + 1);
  d[0] = detail::initial<T>(mdp);
  for (int h = 0; h < mdp.horizon(); ++h) {
    d[detail::uz(h) + 1].resize(d[0].size());
    detail::propagate(mdp, tab, d[detail::uz(h)], d[detail::uz(h) + 1]);
  }
  return d;
}

template <class T>
ValueTables<T> value_tables(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  detail::check_policy_fits(mdp, policy);
  const auto tab = policy_table(policy);
  const int S = mdp.num_states(), A = mdp.num_actions(), H = mdp.horizon();
  const std::size_t SA = detail::uz(S) * detail::uz(A);
  require_memory(mdp.name(), (static_cast<double>(H) * S * A + (H + 1.0) * S) * sizeof(T),
                 "H x S x A and (H + 1) x S value tables, H = " + std::to_string(H) + ", S = " + std::to_string(S) +
                     ", A = " + std::to_string(A));
  ValueTables<T> vt;
  vt.Q.assign(detail::uz(H) * SA, T(0.0));
  vt.U.assign((detail::uz(H) + 1) * detail::uz(S), T(0.0));
  const T gamma(mdp.gamma());
  for (int h = H - 1; h >= 0; --h) {
    const T* Un = vt.U.data() + detail::uz(h + 1) * detail::uz(S);
    for (int s = 0; s < S; ++s) {
      T u(0.0);
      for (int a = 0; a < A; ++a) {
        T q(0.0);
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
          q += T(mdp.probability(k)) * (T(mdp.reward(k)) + gamma * Un[mdp.next_state(k)]);
        vt.Q[detail::uz(h) * SA + detail::uz(s) * detail::uz(A) + detail::uz(a)] = q;
        u += tab.pi_row(s)[a] * q;
      }
      vt.U[detail::uz(h) * detail::uz(S) + detail::uz(s)] = u;
    }
  }
  return vt;
}

template <class T>
ExactAnalysis<T> analyze(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy, const AnalysisRequest& request) {
  detail::check_policy_fits(mdp, policy);
  const auto tab = policy_table(policy);
  const int S = mdp.num_states(), A = mdp.num_actions(), H = mdp.horizon();
  const std::size_t uS = detail::uz(S), uA = detail::uz(A);
  ExactAnalysis<T> out;
  const bool need_d = request.gradient || request.fisher || request.keep_state_distributions;
  require_memory(
      mdp.name(),
      ((need_d ? H + 1.0 : 0.0) * S + 3.0 * S * A + (request.fisher ? static_cast<double>(S) * A * A : 0.0)) *
          sizeof(T),
      "(H + 1) x S state distributions, S x A gradient weights and S blocks of A x A, H = " + std::to_string(H) +
          ", S = " + std::to_string(S) + ", A = " + std::to_string(A));
  // Forward pass: d_0..d_H (kept only as long as needed).
  std::vector<std::vector<T>> d;
  if (need_d) {
    d.resize(detail::uz(H) + 1);
    d[0] = detail::initial<T>(mdp);
    for (int h = 0; h < H; ++h) {
      d[detail::uz(h) + 1].resize(uS);
      detail::propagate(mdp, tab, d[detail::uz(h)], d[detail::uz(h) + 1]);
    }
    out.average_occupancy.assign(uS, T(0.0));
    for (int h = 0; h < H; ++h)
      for (std::size_t s = 0; s < uS; ++s) out.average_occupancy[s] += d[detail::uz(h)][s];
    const T invH = T(1.0) / T(static_cast<double>(H));
    for (auto& c : out.average_occupancy) c *= invH;
  }
  // Backward pass: Q_h, U_h on the fly; gradient weights w(s,a) = sum_h gamma^h d_h(s) pi (Q_h - U_h).
  const auto gp = detail::gamma_powers<T>(mdp.gamma(), H);
  const T gamma(mdp.gamma());
  std::vector<T> U(uS, T(0.0)), Un(uS, T(0.0)), q(uA), w;
  if (request.gradient) w.assign(uS * uA, T(0.0));
  for (int h = H - 1; h >= 0; --h) {
    std::swap(U, Un);  // Un = U_{h+1}
    for (int s = 0; s < S; ++s) {
      const T* pi = tab.pi_row(s);
      T u(0.0);
      for (int a = 0; a < A; ++a) {
        T qa(0.0);
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
          qa += T(mdp.probability(k)) * (T(mdp.reward(k)) + gamma * Un[detail::uz(mdp.next_state(k))]);
        q[detail::uz(a)] = qa;
        u += pi[a] * qa;
      }
      U[detail::uz(s)] = u;
      if (request.gradient) {
        const T c = gp[detail::uz(h)] * d[detail::uz(h)][detail::uz(s)];
        if (c != T(0.0))
          for (int a = 0; a < A; ++a) w[detail::uz(s) * uA + detail::uz(a)] += c * pi[a] * (q[detail::uz(a)] - u);
      }
    }
  }
  out.value = T(0.0);
  for (int s = 0; s < S; ++s) out.value += T(mdp.initial_distribution()[detail::uz(s)]) * U[detail::uz(s)];
  if (request.gradient) {
    // grad = sum_s sum_a w(s,a) psi(s,a) = sum_s Phi_s (w_s - pi_s sum_a w(s,a)) on I(s).
    const auto& param = policy.parametrization();
    out.gradient.assign(detail::uz(policy.num_params()), T(0.0));
    std::vector<T> centred(uA);
    for (int s = 0; s < S; ++s) {
      const T* pi = tab.pi_row(s);
      const T* ws = w.data() + detail::uz(s) * uA;
      T sw(0.0);
      for (std::size_t a = 0; a < uA; ++a) sw += ws[a];
      for (std::size_t a = 0; a < uA; ++a) centred[a] = ws[a] - pi[a] * sw;
      const auto I = param.support(s);
      const auto Phi = param.local_features(s);
      const std::size_t m = I.size();
      if (param.kind() == PolicyKind::TabularSoftmax) {
        for (std::size_t a = 0; a < uA; ++a) out.gradient[detail::uz(I[a])] += centred[a];
      } else {
        for (std::size_t i = 0; i < m; ++i) {
          T acc(0.0);
          for (std::size_t a = 0; a < uA; ++a) {
            const double f = Phi[a * m + i];
            if (f != 0.0) acc += T(f) * centred[a];
          }
          out.gradient[detail::uz(I[i])] += acc;
        }
      }
    }
  }
  if (request.fisher) out.fisher = detail::fisher_from_weights(policy, tab, out.average_occupancy);
  if (request.keep_state_distributions) out.state_distributions = std::move(d);
  return out;
}

template <class T>
T value(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  return analyze(mdp, policy, {false, false, false}).value;
}

template <class T>
std::vector<T> policy_gradient(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  return analyze(mdp, policy, {true, false, false}).gradient;
}

template <class T>
BlockFisher<T> fisher_information_horizon_averaged(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  return analyze(mdp, policy, {false, true, false}).fisher;
}

template <class T>
BlockFisher<T> fisher_information_discounted(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy,
                                             double tail_tolerance) {
  detail::check_policy_fits(mdp, policy);
  const auto tab = policy_table(policy);
  return detail::fisher_from_weights(policy, tab, detail::discounted_occupancy(mdp, tab, tail_tolerance));
}

template <class T>
std::vector<T> discounted_state_visitation(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy,
                                           double tail_tolerance) {
  detail::check_policy_fits(mdp, policy);
  const auto tab = policy_table(policy);
  auto e = detail::discounted_occupancy(mdp, tab, tail_tolerance);
  for (auto& x : e) x *= T(1.0 - mdp.gamma());
  return e;
}

template <class T>
T trajectory_kl(const TabularMdp& mdp, const SoftmaxPolicy<T>& p, const SoftmaxPolicy<T>& q) {
  detail::check_policy_fits(mdp, p);
  detail::check_policy_fits(mdp, q);
  const auto tp = policy_table(p), tq = policy_table(q);
  const int S = mdp.num_states(), A = mdp.num_actions();
  std::vector<T> d = detail::initial<T>(mdp), next(d.size());
  T kl(0.0);
  for (int h = 0; h < mdp.horizon(); ++h) {
    for (int s = 0; s < S; ++s) {
      if (d[detail::uz(s)] == T(0.0)) continue;
      T k(0.0);
      for (int a = 0; a < A; ++a) k += tp.pi_row(s)[a] * (tp.log_pi_row(s)[a] - tq.log_pi_row(s)[a]);
      kl += d[detail::uz(s)] * k;
    }
    if (h + 1 < mdp.horizon()) {
      detail::propagate(mdp, tp, d, next);
      std::swap(d, next);
    }
  }
  return kl;
}

template <class T>
T importance_weight_moment(const TabularMdp& mdp, const SoftmaxPolicy<T>& sampling_theta,
                           const SoftmaxPolicy<T>& theta_other, double k) {
  using std::exp;
  detail::check_policy_fits(mdp, sampling_theta);
  detail::check_policy_fits(mdp, theta_other);
  if (!std::isfinite(k)) throw InvalidInput("importance_weight_moment", "k", "", format_value(k), "finite");
  const auto tn = policy_table(sampling_theta), to = policy_table(theta_other);
  const int S = mdp.num_states(), A = mdp.num_actions();
  // In log space throughout, so that a moment beyond the double range comes out as +inf (not
  // inf * 0 = NaN): lm(s,a) = k log pi_other - (k-1) log pi = log(pi_other^k / pi^{k-1}), and
  // lv_h(s) = log sum_a exp(lm(s,a)) sum_s' P(s'|s,a) exp(lv_{h+1}(s')), by log-sum-exp.
  using std::log;
  std::vector<T> lm(detail::uz(S) * detail::uz(A));
  const T kk(k), k1(k - 1.0);
  for (std::size_t i = 0; i < lm.size(); ++i) lm[i] = kk * to.log_pi[i] - k1 * tn.log_pi[i];
  std::vector<T> lv(detail::uz(S), T(0.0)), lvn(detail::uz(S));
  const auto lse = [](const std::vector<T>& x, const std::vector<T>& w) {  // log sum_i w_i exp(x_i), w_i > 0
    T mx = x[0];
    for (const auto& v : x)
      if (v > mx) mx = v;
    T acc(0.0);
    for (std::size_t i = 0; i < x.size(); ++i) acc += w[i] * exp(x[i] - mx);
    return mx + log(acc);
  };
  std::vector<T> xs, ws;
  for (int h = mdp.horizon() - 1; h >= 0; --h) {
    for (int s = 0; s < S; ++s) {
      xs.clear();
      ws.clear();
      for (int a = 0; a < A; ++a)
        for (auto j = mdp.row_begin(s, a); j < mdp.row_end(s, a); ++j) {
          xs.push_back(lm[detail::uz(s) * detail::uz(A) + detail::uz(a)] + lv[detail::uz(mdp.next_state(j))]);
          ws.push_back(T(mdp.probability(j)));
        }
      lvn[detail::uz(s)] = lse(xs, ws);
    }
    std::swap(lv, lvn);
  }
  xs.clear();
  ws.clear();
  for (int s = 0; s < S; ++s) {
    const double p0 = mdp.initial_distribution()[detail::uz(s)];
    if (p0 == 0.0) continue;
    xs.push_back(lv[detail::uz(s)]);
    ws.push_back(T(p0));
  }
  return exp(lse(xs, ws));
}

template <class T>
ReinforceMoments<T> reinforce_moments(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy, double baseline) {
  detail::check_policy_fits(mdp, policy);
  if (!std::isfinite(baseline)) throw InvalidInput("reinforce", "baseline", "", format_value(baseline), "finite");
  const int S = mdp.num_states(), A = mdp.num_actions();
  const std::size_t uS = detail::uz(S), d = detail::uz(policy.num_params());
  if (static_cast<long long>(uS) * static_cast<long long>(d) > kMaxReinforceStateParams)
    throw InvalidInput(
        "reinforce_variance", "S*d", "", std::to_string(uS * d),
        "S*d <= " + std::to_string(kMaxReinforceStateParams) + " (the moment DP keeps a d-vector per state)");
  const auto tab = policy_table(policy);
  const auto& param = policy.parametrization();
  // State of the DP per s: a_j, c_j (scalars) and b_j (d-vectors), j = 0, 1, 2.
  struct Moments {
    std::vector<T> a[3], c[3], b[3];
    void init(std::size_t S_, std::size_t d_) {
      for (int j = 0; j < 3; ++j) {
        a[j].assign(S_, T(0.0));
        c[j].assign(S_, T(0.0));
        b[j].assign(S_ * d_, T(0.0));
      }
    }
  } cur, nxt;
  cur.init(uS, d);
  nxt.init(uS, d);
  for (std::size_t s = 0; s < uS; ++s) cur.a[0][s] = T(mdp.initial_distribution()[s]);
  const auto gp = detail::gamma_powers<T>(mdp.gamma(), mdp.horizon());
  std::vector<T> psi, X[3];
  for (auto& x : X) x.resize(d);
  for (int h = 0; h < mdp.horizon(); ++h) {
    nxt.init(uS, d);
    for (int s = 0; s < S; ++s) {
      const std::size_t us = detail::uz(s);
      if (cur.a[0][us] == T(0.0)) continue;  // a_0 = P(s_h = s); zero mass carries nothing
      const T* pi = tab.pi_row(s);
      const auto I = param.support(s);
      psi.resize(I.size());
      for (int a = 0; a < A; ++a) {
        policy.local_score(s, a, pi, psi.data());
        // X_j = b_j(s) + psi a_j(s);  Y_j = c_j(s) + 2 psi . b_j(s) + ||psi||^2 a_j(s).
        T Y[3], psi2(0.0);
        for (std::size_t i = 0; i < I.size(); ++i) psi2 += psi[i] * psi[i];
        for (int j = 0; j < 3; ++j) {
          const T* bj = cur.b[j].data() + us * d;
          std::copy(bj, bj + d, X[j].begin());
          T dot(0.0);
          for (std::size_t i = 0; i < I.size(); ++i) {
            X[j][detail::uz(I[i])] += psi[i] * cur.a[j][us];
            dot += psi[i] * bj[I[i]];
          }
          Y[j] = cur.c[j][us] + T(2.0) * dot + psi2 * cur.a[j][us];
        }
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k) {
          const std::size_t sn = detail::uz(mdp.next_state(k));
          const T w = pi[a] * T(mdp.probability(k));
          const T r = gp[detail::uz(h)] * T(mdp.reward(k));
          const T r2 = r * r;
          // (R + r)^0 = 1, (R + r)^1 = R + r, (R + r)^2 = R^2 + 2 r R + r^2.
          nxt.a[0][sn] += w * cur.a[0][us];
          nxt.a[1][sn] += w * (cur.a[1][us] + r * cur.a[0][us]);
          nxt.a[2][sn] += w * (cur.a[2][us] + T(2.0) * r * cur.a[1][us] + r2 * cur.a[0][us]);
          nxt.c[0][sn] += w * Y[0];
          nxt.c[1][sn] += w * (Y[1] + r * Y[0]);
          nxt.c[2][sn] += w * (Y[2] + T(2.0) * r * Y[1] + r2 * Y[0]);
          T* b0 = nxt.b[0].data() + sn * d;
          T* b1 = nxt.b[1].data() + sn * d;
          T* b2 = nxt.b[2].data() + sn * d;
          for (std::size_t i = 0; i < d; ++i) {
            b0[i] += w * X[0][i];
            b1[i] += w * (X[1][i] + r * X[0][i]);
            b2[i] += w * (X[2][i] + T(2.0) * r * X[1][i] + r2 * X[0][i]);
          }
        }
      }
    }
    std::swap(cur, nxt);
  }
  ReinforceMoments<T> out;
  const T b(baseline);
  out.mean.assign(d, T(0.0));
  T c0(0.0), c1(0.0), c2(0.0);
  for (std::size_t s = 0; s < uS; ++s) {
    c0 += cur.c[0][s];
    c1 += cur.c[1][s];
    c2 += cur.c[2][s];
    for (std::size_t i = 0; i < d; ++i) out.mean[i] += cur.b[1][s * d + i] - b * cur.b[0][s * d + i];
  }
  // E||S (R - b)||^2 = E||S||^2 R^2 - 2 b E||S||^2 R + b^2 E||S||^2.
  out.second_moment = c2 - T(2.0) * b * c1 + b * b * c0;
  T m2(0.0);
  for (const auto& x : out.mean) m2 += x * x;
  out.variance = out.second_moment - m2;
  return out;
}

template <class T>
T score_product_moment(const TabularMdp& mdp, const SoftmaxPolicy<T>& theta, const SoftmaxPolicy<T>& theta_A,
                       const SoftmaxPolicy<T>& theta_B, const SoftmaxPolicy<T>& theta_x, double k, double baseline) {
  using std::exp;
  for (const auto* p : {&theta, &theta_A, &theta_B, &theta_x}) detail::check_policy_fits(mdp, *p);
  if (!std::isfinite(k) || !std::isfinite(baseline))
    throw InvalidInput("score_product_moment", "k, baseline", "", format_value(k) + ", " + format_value(baseline),
                       "finite");
  const int S = mdp.num_states(), A = mdp.num_actions();
  const std::size_t uS = detail::uz(S), d = detail::uz(theta.num_params());
  if (static_cast<long long>(uS) * static_cast<long long>(d) > kMaxReinforceStateParams)
    throw InvalidInput("score_product_moment", "S*d", "", std::to_string(uS * d),
                       "S*d <= " + std::to_string(kMaxReinforceStateParams));
  const auto t0 = policy_table(theta), tA = policy_table(theta_A), tB = policy_table(theta_B),
             tx = policy_table(theta_x);
  const auto& param = theta.parametrization();
  // Per state s at step h: a_j = E[W 1{s_h=s} R^j], bA_j = E[W 1 S_A R^j], bB_j likewise,
  // c_j = E[W 1 S_A.S_B R^j], j = 0..2, W the running weight prod (pi_x/pi)^k.
  struct M {
    std::vector<T> a[3], c[3], bA[3], bB[3];
    void init(std::size_t S_, std::size_t d_) {
      for (int j = 0; j < 3; ++j) {
        a[j].assign(S_, T(0.0));
        c[j].assign(S_, T(0.0));
        bA[j].assign(S_ * d_, T(0.0));
        bB[j].assign(S_ * d_, T(0.0));
      }
    }
  } cur, nxt;
  cur.init(uS, d);
  for (std::size_t s = 0; s < uS; ++s) cur.a[0][s] = T(mdp.initial_distribution()[s]);
  const auto gp = detail::gamma_powers<T>(mdp.gamma(), mdp.horizon());
  std::vector<T> pA, pB, XA[3], XB[3];
  for (int j = 0; j < 3; ++j) {
    XA[j].resize(d);
    XB[j].resize(d);
  }
  const T kk(k);
  for (int h = 0; h < mdp.horizon(); ++h) {
    nxt.init(uS, d);
    for (int s = 0; s < S; ++s) {
      const std::size_t us = detail::uz(s);
      if (cur.a[0][us] == T(0.0) && cur.a[1][us] == T(0.0) && cur.a[2][us] == T(0.0)) continue;
      const auto I = param.support(s);
      pA.resize(I.size());
      pB.resize(I.size());
      for (int a = 0; a < A; ++a) {
        theta_A.local_score(s, a, tA.pi_row(s), pA.data());
        theta_B.local_score(s, a, tB.pi_row(s), pB.data());
        const T wpol = t0.pi_row(s)[a] * exp(kk * (tx.log_pi_row(s)[a] - t0.log_pi_row(s)[a]));
        T Y[3], ab(0.0);
        for (std::size_t i = 0; i < I.size(); ++i) ab += pA[i] * pB[i];
        for (int j = 0; j < 3; ++j) {
          const T* bAj = cur.bA[j].data() + us * d;
          const T* bBj = cur.bB[j].data() + us * d;
          std::copy(bAj, bAj + d, XA[j].begin());
          std::copy(bBj, bBj + d, XB[j].begin());
          // (S_A + psi_A).(S_B + psi_B) = S_A.S_B + psi_A.S_B + S_A.psi_B + psi_A.psi_B
          T cross(0.0);
          for (std::size_t i = 0; i < I.size(); ++i) {
            XA[j][detail::uz(I[i])] += pA[i] * cur.a[j][us];
            XB[j][detail::uz(I[i])] += pB[i] * cur.a[j][us];
            cross += pA[i] * bBj[I[i]] + pB[i] * bAj[I[i]];
          }
          Y[j] = cur.c[j][us] + cross + ab * cur.a[j][us];
        }
        for (auto e = mdp.row_begin(s, a); e < mdp.row_end(s, a); ++e) {
          const std::size_t sn = detail::uz(mdp.next_state(e));
          const T w = wpol * T(mdp.probability(e));
          const T r = gp[detail::uz(h)] * T(mdp.reward(e)), r2 = r * r;
          nxt.a[0][sn] += w * cur.a[0][us];
          nxt.a[1][sn] += w * (cur.a[1][us] + r * cur.a[0][us]);
          nxt.a[2][sn] += w * (cur.a[2][us] + T(2.0) * r * cur.a[1][us] + r2 * cur.a[0][us]);
          nxt.c[0][sn] += w * Y[0];
          nxt.c[1][sn] += w * (Y[1] + r * Y[0]);
          nxt.c[2][sn] += w * (Y[2] + T(2.0) * r * Y[1] + r2 * Y[0]);
          for (const auto& pair : {std::make_pair(&nxt.bA, &XA), std::make_pair(&nxt.bB, &XB)}) {
            T* b0 = (*pair.first)[0].data() + sn * d;
            T* b1 = (*pair.first)[1].data() + sn * d;
            T* b2 = (*pair.first)[2].data() + sn * d;
            const auto& X = *pair.second;
            for (std::size_t i = 0; i < d; ++i) {
              b0[i] += w * X[0][i];
              b1[i] += w * (X[1][i] + r * X[0][i]);
              b2[i] += w * (X[2][i] + T(2.0) * r * X[1][i] + r2 * X[0][i]);
            }
          }
        }
      }
    }
    std::swap(cur, nxt);
  }
  const T b(baseline);
  T c0(0.0), c1(0.0), c2(0.0);
  for (std::size_t s = 0; s < uS; ++s) {
    c0 += cur.c[0][s];
    c1 += cur.c[1][s];
    c2 += cur.c[2][s];
  }
  return c2 - T(2.0) * b * c1 + b * b * c0;
}

template <class T>
std::vector<T> value_hessian(const TabularMdp& mdp, const SoftmaxPolicy<T>& policy) {
  using D = Dual<T>;
  const std::size_t d = detail::uz(policy.num_params());
  require_memory(mdp.name(), static_cast<double>(d) * d * sizeof(T), "the d^2 Hessian, d = " + std::to_string(d));
  std::vector<T> Hm(d * d);
  std::vector<D> th(d);
  for (std::size_t i = 0; i < d; ++i) th[i] = D(policy.theta()[i], T(0.0));
  for (std::size_t k = 0; k < d; ++k) {
    th[k].d = T(1.0);
    const SoftmaxPolicy<D> pk(policy.parametrization_ptr(), th);
    const auto g = analyze(mdp, pk, {true, false, false}).gradient;
    for (std::size_t i = 0; i < d; ++i) Hm[i * d + k] = g[i].d;
    th[k].d = T(0.0);
  }
  return Hm;
}

}  // namespace mdnpg::tabular
