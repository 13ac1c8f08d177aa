// Value propagation (lib/include/mdnpg/core/value_propagation.hpp) against the exact layer and
// an independent re-implementation: the sampled saddle gradients are unbiased for the exact ones
// with the transitions of a length-H trajectory as on-policy samples (enumeration of every
// trajectory; negative control: s^H read as terminal is biased), the exact objective's
// identities (zero residual at the soft optimum, policy-evaluation consistency, the regularised
// value against a long-horizon DP), the single-agent loop replayed by hand, the W = J/n consensus
// identity, determinism for any thread count, learning on a tiny Garnet with broken-update
// negative controls, and option validation.
#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <limits>

#include "mdnpg/core/value_propagation.hpp"
#include "mdnpg/tabular/enumeration.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "support/models.hpp"
#include "support/common.hpp"
#include "support/enumeration.hpp"

namespace mdnpg::core {
namespace {
using tabular::SoftmaxPolicy;
using tabular::TrajectoryVisit;
using test::kU;

std::size_t uz(long long i) { return static_cast<std::size_t>(i); }

using test::to_trajectory;

using test::max_abs;
using test::max_abs_diff;
std::vector<double> random_vector(std::size_t n, double lo, double hi, Rng& rng) {
  std::vector<double> v(n);
  for (auto& x : v) x = rng.uniform(lo, hi);
  return v;
}

/// The gradients of Lhat written out for tabular softmax (psi(s,a)_{s,b} = 1[b = a] - pi(b|s)),
/// independently of the library. `terminal_last` reads s^H as terminal (V(s^H) := 0): the
/// finite-horizon reading the method does NOT use (negative control).
struct Reference {
  double value = 0;
  std::vector<double> gV, gT, gR;
};
Reference reference_gradients(const std::vector<Trajectory>& batch, const SoftmaxPolicy<double>& p,
                              const std::vector<double>& V, const std::vector<double>& rho, double gamma, double lambda,
                              bool terminal_last = false) {
  const int S = p.num_states(), A = p.num_actions();
  Reference g;
  g.gV.assign(uz(S), 0.0);
  g.gT.assign(uz(S * A), 0.0);
  g.gR.assign(uz(S * A), 0.0);
  double K = 0;
  for (const auto& tau : batch) K += static_cast<double>(tau.actions.size());
  std::vector<double> pi(uz(A)), lp(uz(A));
  for (const auto& tau : batch)
    for (std::size_t h = 0; h < tau.actions.size(); ++h) {
      const int s = tau.states[h], a = tau.actions[h], s1 = tau.states[h + 1];
      const bool cut = terminal_last && h + 1 == tau.actions.size();
      p.probabilities(s, pi.data());
      p.log_probabilities(s, lp.data());
      const double r = rho[uz(s * A + a)];
      const double delta = tau.rewards[h] + (cut ? 0.0 : gamma * V[uz(s1)]) - V[uz(s)] - lambda * lp[uz(a)];
      g.value += (2 * r * delta - r * r) / K;
      g.gR[uz(s * A + a)] += 2 * (delta - r) / K;
      if (!cut) g.gV[uz(s1)] += 2 * r * gamma / K;
      g.gV[uz(s)] -= 2 * r / K;
      for (int b = 0; b < A; ++b) g.gT[uz(s * A + b)] -= 2 * lambda * r / K * ((b == a ? 1.0 : 0.0) - pi[uz(b)]);
    }
  return g;
}

/// E_{tau ~ p(.|theta)}[f(tau)] by enumeration, with the summation error bound of its terms.
struct EnumeratedMean {
  std::vector<double> mean;
  double abs_sum = 0;
  long long terms = 0;
  double bound() const { return 8 * tol::sum_bound(uz(terms), abs_sum); }
};
template <class F>
EnumeratedMean enumerated_mean(const tabular::TabularMdp& m, const SoftmaxPolicy<double>& theta, F f) {
  EnumeratedMean e;
  tabular::for_each_trajectory(m, theta, [&](const TrajectoryVisit& v) {
    const auto x = f(to_trajectory(v));
    if (e.mean.empty()) e.mean.assign(x.size(), 0.0);
    double mx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      e.mean[i] += v.probability * x[i];
      mx = std::max(mx, std::abs(x[i]));
    }
    e.abs_sum += v.probability * mx;
    ++e.terms;
  });
  return e;
}
/// value, grad_V, grad_theta, grad_rho concatenated.
std::vector<double> flat(double value, const std::vector<double>& a, const std::vector<double>& b,
                         const std::vector<double>& c) {
  std::vector<double> x{value};
  x.insert(x.end(), a.begin(), a.end());
  x.insert(x.end(), b.begin(), b.end());
  x.insert(x.end(), c.begin(), c.end());
  return x;
}

tabular::TabularMdp tiny(std::uint64_t seed, int H = 3) {
  return test::random_tiny_mdp(seed, {.S = 3, .A = 2, .H = H, .gamma = 0.9});
}
/// A lazy ring: W_ii = 1/2, 1/4 to each neighbour (doubly stochastic; unlike the uniform ring
/// (I + A)/3, which is J/3 for n = 3, it does not average in one step).
Eigen::MatrixXd lazy_ring(int n) {
  Eigen::MatrixXd W = 0.5 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    W(i, (i + 1) % n) += 0.25;
    W(i, (i + n - 1) % n) += 0.25;
  }
  return W;
}
AgentModels one_model(const tabular::TabularMdp& m) {
  return {{m}, tabular::SoftmaxParametrization::tabular(m.num_states(), m.num_actions())};
}
/// Garnet(S = 3, A = 2, b = 2) per agent (each its own seed): the tiny multi-task setting.
AgentModels garnet_agents(int n) {
  AgentModels m;
  for (int i = 0; i < n; ++i)
    m.mdps.push_back(tabular::garnet({.num_states = 3,
                                      .num_actions = 2,
                                      .branching = 2,
                                      .gamma = 0.9,
                                      .horizon = 10,
                                      .seed = 40 + static_cast<std::uint64_t>(i)}));
  m.parametrization = tabular::SoftmaxParametrization::tabular(3, 2);
  return m;
}

// ---------------------------------------------------------------------------------------------
// Sampled vs exact saddle gradients
// ---------------------------------------------------------------------------------------------

TEST(ValuePropagation, SampledGradientsMatchTheIndependentFormula) {
  const auto m = tiny(11, 4);
  Rng rng(5);
  const auto param = tabular::SoftmaxParametrization::tabular(3, 2);
  const SoftmaxPolicy<double> p(param, random_vector(6, -1, 1, rng));
  const auto V = random_vector(3, -2, 2, rng), rho = random_vector(6, -1, 1, rng);
  const auto tab = tabular::policy_table(p);
  std::vector<Trajectory> batch;
  for (int b = 0; b < 3; ++b) batch.push_back(sample_trajectory(m, tab, rng));
  const auto g = sampled_saddle_gradients(batch, p, V, rho, m.gamma(), 0.3);
  const auto r = reference_gradients(batch, p, V, rho, m.gamma(), 0.3);
  const double tolerance = 64 * kU * (1 + max_abs(V) + max_abs(rho)) * (1 + max_abs(rho));
  EXPECT_NEAR(g.value, r.value, tolerance);
  EXPECT_LE(max_abs_diff(g.grad_value, r.gV), tolerance);
  EXPECT_LE(max_abs_diff(g.grad_theta, r.gT), tolerance);
  EXPECT_LE(max_abs_diff(g.grad_dual, r.gR), tolerance);
}

TEST(ValuePropagation, SampledGradientsAreUnbiasedWithTransitionsAsOnPolicySamples) {
  // E over one length-H trajectory of the sampled (value, gradients) = the exact saddle function
  // and its mu-frozen gradients with mu(s,a) = c(s) pi(a|s): the finite-horizon -> stationary map.
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const auto m = tiny(seed, 3);
    Rng rng(seed);
    const auto param = tabular::SoftmaxParametrization::tabular(3, 2);
    const SoftmaxPolicy<double> p(param, random_vector(6, -1, 1, rng));
    const auto V = random_vector(3, -2, 2, rng), rho = random_vector(6, -1, 1, rng);
    const double lambda = 0.4;
    const auto ex = exact_saddle_gradients(m, p, V, rho, lambda);
    const auto want = flat(ex.value, ex.grad_value, ex.grad_theta, ex.grad_dual);
    const auto e = enumerated_mean(m, p, [&](const Trajectory& tau) {
      const auto g = sampled_saddle_gradients({tau}, p, V, rho, m.gamma(), lambda);
      return flat(g.value, g.grad_value, g.grad_theta, g.grad_dual);
    });
    EXPECT_LE(max_abs_diff(e.mean, want), e.bound() + 64 * kU * max_abs(want)) << "seed " << seed;
    // Negative control: reading s^H as terminal (no bootstrap on the last transition) is biased.
    const auto cut = enumerated_mean(m, p, [&](const Trajectory& tau) {
      const auto g = reference_gradients({tau}, p, V, rho, m.gamma(), lambda, true);
      return flat(g.value, g.gV, g.gT, g.gR);
    });
    EXPECT_GT(max_abs_diff(cut.mean, want), 1e-3) << "seed " << seed;
  }
}

// ---------------------------------------------------------------------------------------------
// The exact objective
// ---------------------------------------------------------------------------------------------

TEST(ValuePropagation, ResidualVanishesAtTheSoftOptimumAndOnlyThere) {
  const double lambda = 0.5;
  const auto m = tiny(31, 5);
  const auto models = one_model(m);
  const auto so = soft_optimum(m, lambda);
  const auto at_opt = value_propagation_objective(models, so.logits, so.value, lambda);
  const double scale = 1 + max_abs(so.value);
  EXPECT_LE(max_abs(at_opt.optimal_dual), 1e-11 * scale);
  EXPECT_LE(at_opt.residual, 1e-22 * scale * scale);
  EXPECT_NEAR(at_opt.regularized_value, so.regularized_value, 1e-11 * scale);
  EXPECT_LE(
      max_abs_diff(regularized_discounted_values(m, SoftmaxPolicy<double>(models.parametrization, so.logits), lambda),
                   so.value),
      1e-11 * scale);
  // Negative controls: a shifted V (delta changes by (gamma - 1) c) and another policy are not
  // consistent, and no policy beats the soft optimum's J_lambda.
  auto shifted = so.value;
  for (auto& x : shifted) x += 0.1;
  EXPECT_GT(value_propagation_objective(models, so.logits, shifted, lambda).residual, 1e-5);
  Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    const auto th = random_vector(6, -3, 3, rng);
    const auto o = value_propagation_objective(models, th, so.value, lambda);
    EXPECT_GT(o.residual, 1e-8);
    EXPECT_LE(o.regularized_value, so.regularized_value + 1e-11 * scale);
  }
}

TEST(ValuePropagation, RegularizedValueIsPolicyEvaluationOfTheSoftConsistency) {
  const double lambda = 0.3;
  const auto m = tiny(41, 4);
  const auto param = tabular::SoftmaxParametrization::tabular(3, 2);
  Rng rng(8);
  const SoftmaxPolicy<double> p(param, random_vector(6, -2, 2, rng));
  const auto tab = tabular::policy_table(p);
  const auto Vpi = regularized_discounted_values(m, p, lambda);
  const double scale = 1 + max_abs(Vpi);
  // sum_a pi(a|s) deltabar(s,a) = 0 at V = V_lambda^pi (and not for another lambda).
  const auto delta = expected_consistency_residual(m, p, Vpi, lambda);
  const auto other = expected_consistency_residual(m, p, Vpi, lambda + 0.2);
  for (int s = 0; s < 3; ++s) {
    double mean = 0, mean_other = 0;
    for (int a = 0; a < 2; ++a) {
      mean += tab.pi_row(s)[a] * delta[uz(s * 2 + a)];
      mean_other += tab.pi_row(s)[a] * other[uz(s * 2 + a)];
    }
    EXPECT_LE(std::abs(mean), 64 * kU * scale) << "s " << s;
    EXPECT_GT(std::abs(mean_other), 1e-3) << "s " << s;
  }
  // Second route: the finite-horizon DP with the entropy frozen into the rewards, at a horizon
  // whose discounted tail gamma^H max|r| / (1 - gamma) is far below rounding.
  std::vector<double> rew(uz(m.num_entries()));
  for (int s = 0; s < 3; ++s) {
    double ent = 0;
    for (int a = 0; a < 2; ++a) ent -= tab.pi_row(s)[a] * tab.log_pi_row(s)[a];
    for (int a = 0; a < 2; ++a)
      for (auto k = m.row_begin(s, a); k < m.row_end(s, a); ++k) rew[uz(k)] = m.reward(k) + lambda * ent;
  }
  const auto long_h = m.with_rewards(rew, "entropy-frozen").with_horizon(800);
  double J = 0;
  for (int s = 0; s < 3; ++s) J += m.initial_distribution()[uz(s)] * Vpi[uz(s)];
  EXPECT_NEAR(tabular::value(long_h, p), J, 1e-12 * scale);
  EXPECT_NEAR(value_propagation_objective(one_model(m), p.theta(), Vpi, lambda).regularized_value, J, 64 * kU * scale);
}

TEST(ValuePropagation, TransitionDistributionIsTheHorizonAveragedOccupancyTimesPi) {
  const auto m = tiny(51, 4);
  const auto param = tabular::SoftmaxParametrization::tabular(3, 2);
  Rng rng(2);
  const SoftmaxPolicy<double> p(param, random_vector(6, -1, 1, rng));
  const auto mu = transition_distribution(m, p);
  const auto an = tabular::analyze(m, p, {false, false, true});
  const auto tab = tabular::policy_table(p);
  double total = 0;
  for (int s = 0; s < 3; ++s)
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(mu[uz(s * 2 + a)], an.average_occupancy[uz(s)] * tab.pi_row(s)[a], 16 * kU);
      total += mu[uz(s * 2 + a)];
    }
  EXPECT_NEAR(total, 1.0, 16 * kU);
}

// ---------------------------------------------------------------------------------------------
// The loop
// ---------------------------------------------------------------------------------------------

/// SGD steps for the tiny models (the defaults are Adam's, tuned on the GridWorld).
ValuePropagationOptions small_options() {
  ValuePropagationOptions o;
  o.optimizer = ValuePropagationOptimizer::Sgd;
  o.dual_step_size = 0.5;
  o.value_step_size = 0.5;
  o.policy_step_size = 20.0;
  o.entropy_weight = 0.1;
  o.batch_size = 2;
  o.iterations = 30;
  o.seed = 17;
  return o;
}

/// Adam on one vector, written out (Kingma and Ba 2015, bias-corrected): the direction
/// -mhat/(sqrt(vhat) + eps) of a loss gradient g.
struct AdamByHand {
  std::vector<double> m, v;
  int k = 0;
  std::vector<double> direction(const std::vector<double>& g, const ValuePropagationOptions& o) {
    if (m.empty()) m.assign(g.size(), 0.0), v.assign(g.size(), 0.0);
    ++k;
    std::vector<double> out(g.size());
    for (std::size_t j = 0; j < g.size(); ++j) {
      m[j] = o.adam_beta1 * m[j] + (1 - o.adam_beta1) * g[j];
      v[j] = o.adam_beta2 * v[j] + (1 - o.adam_beta2) * g[j] * g[j];
      const double mh = m[j] / (1 - std::pow(o.adam_beta1, k)), vh = v[j] / (1 - std::pow(o.adam_beta2, k));
      out[j] = -mh / (std::sqrt(vh) + o.adam_epsilon);
    }
    return out;
  }
};

/// The single-agent on-policy primal-dual method by hand (W = [1], no mixing): M dual steps
/// rho <- rho + beta dir(-grad_rho Lhat), then V <- V + alpha_V dir(grad_V Lhat) and
/// theta <- theta + alpha_theta dir(grad_theta Lhat) at rho^{t+1}, dir = -identity (SGD) or Adam;
/// `jacobi` evaluates the primal gradients at rho^t instead (a wrong update order).
std::vector<double> replay_single_agent(const tabular::TabularMdp& m, const AgentModels& models,
                                        const ValuePropagationOptions& o, bool jacobi) {
  const bool adam = o.optimizer == ValuePropagationOptimizer::Adam;
  const auto dir = [&](AdamByHand& st, std::vector<double> g) {
    if (adam) return st.direction(g, o);
    for (auto& x : g) x = -x;
    return g;
  };
  AdamByHand sr, sv, st;
  Rng rng(derive_seed(o.seed, 0));
  std::vector<double> th(6, 0.0), V(3, 0.0), rho(6, 0.0);
  for (int t = 0; t <= o.iterations; ++t) {
    const SoftmaxPolicy<double> p(models.parametrization, th);
    const auto tab = tabular::policy_table(p);
    std::vector<Trajectory> batch;
    for (int b = 0; b < o.batch_size; ++b) batch.push_back(sample_trajectory(m, tab, rng));
    const auto rho_t = rho;
    for (int k = 0; k < o.dual_steps; ++k) {
      auto g = reference_gradients(batch, p, V, rho, m.gamma(), o.entropy_weight).gR;
      for (auto& x : g) x = -x;
      const auto ur = dir(sr, g);
      for (std::size_t j = 0; j < rho.size(); ++j) rho[j] += o.dual_step_size * ur[j];
    }
    const auto g = reference_gradients(batch, p, V, jacobi ? rho_t : rho, m.gamma(), o.entropy_weight);
    const auto uv = dir(sv, g.gV), ut = dir(st, g.gT);
    for (std::size_t j = 0; j < V.size(); ++j) V[j] += o.value_step_size * uv[j];
    for (std::size_t j = 0; j < th.size(); ++j) th[j] += o.policy_step_size * ut[j];
  }
  return flat(0, th, V, rho);
}

TEST(ValuePropagation, OneAgentIsTheSingleAgentPrimalDualMethodReplayedByHand) {
  const auto m = tiny(61, 4);
  const auto models = one_model(m);
  const Eigen::MatrixXd W = Eigen::MatrixXd::Ones(1, 1);  // J/n for n = 1
  const InProcessCommunicator comm(W);
  auto o = small_options();
  const std::vector<double> theta0(6, 0.0);
  for (const auto opt : {ValuePropagationOptimizer::Sgd, ValuePropagationOptimizer::Adam})
    for (const int M : {1, 3}) {
      o.optimizer = opt;
      o.dual_steps = M;
      if (opt == ValuePropagationOptimizer::Adam) o.dual_step_size = o.value_step_size = o.policy_step_size = 0.05;
      const auto run = run_value_propagation_detailed(models, comm, theta0, o);
      const auto& R = run.result;
      const auto got = flat(0, std::vector<double>(R.theta_final.data(), R.theta_final.data() + 6),
                            std::vector<double>(run.value_final.data(), run.value_final.data() + 3),
                            std::vector<double>(run.dual_final.data(), run.dual_final.data() + 6));
      const auto want = replay_single_agent(m, models, o, false);
      EXPECT_LE(max_abs_diff(got, want), 1e-10 * (1 + max_abs(want)))
          << "Adam " << (opt == ValuePropagationOptimizer::Adam) << " M " << M;
      // Negative control: the update order matters.
      EXPECT_GT(max_abs_diff(got, replay_single_agent(m, models, o, true)), 1e-4);
      ASSERT_EQ(R.records.size(), uz(o.iterations + 1));
      EXPECT_EQ(R.records[0].consensus_error, 0.0);
    }
}

TEST(ValuePropagation, CompleteAveragingLeavesOnlyTheLocalSteps) {
  // With W = J/n, mixing returns the mean, so theta^{t+1} - 1 thetabar^{t+1} = alpha (d^t - dbar^t):
  // consensus_error(t+1) = alpha^2 (||d^t||^2 - n ||dbar^t||^2). On the ring it is not (control).
  const int n = 3;
  const auto models = garnet_agents(n);
  const auto o = small_options();
  const std::vector<double> theta0(6, 0.0);
  const auto check = [&](const Eigen::MatrixXd& W) {
    const auto res = run_value_propagation(models, InProcessCommunicator(W), theta0, o);
    double worst = 0;
    for (std::size_t t = 0; t + 1 < res.records.size(); ++t) {
      const auto& r = res.records[t];
      const double want = o.policy_step_size * o.policy_step_size * (r.direction_norm2 - n * r.mean_direction_norm2);
      worst = std::max(worst, std::abs(res.records[t + 1].consensus_error - want) / std::max(want, 1e-300));
      EXPECT_LE(r.mean_update_identity_residual, 1e-12) << "t " << t;
    }
    return worst;
  };
  EXPECT_LE(check(Eigen::MatrixXd::Constant(n, n, 1.0 / n)), 1e-8);
  EXPECT_GT(check(lazy_ring(n)), 1e-3);
}

TEST(ValuePropagation, DeterministicForAnyThreadCount) {
  const auto models = garnet_agents(3);
  const InProcessCommunicator comm(lazy_ring(3));
  auto o = small_options();
  const std::vector<double> theta0(6, 0.0);
  const auto a = run_value_propagation(models, comm, theta0, o);
  const auto b = run_value_propagation(models, comm, theta0, o);
  o.threads = 3;
  const auto c = run_value_propagation(models, comm, theta0, o);
  o.optimizer = ValuePropagationOptimizer::Adam;
  o.dual_step_size = o.value_step_size = o.policy_step_size = 0.05;
  const auto adam1 = run_value_propagation(models, comm, theta0, o);
  o.threads = 1;
  EXPECT_EQ(adam1.theta_final, run_value_propagation(models, comm, theta0, o).theta_final);
  EXPECT_NE(adam1.theta_final, a.theta_final);
  o = small_options();
  for (const auto* x : {&b, &c}) {
    ASSERT_EQ(a.records.size(), x->records.size());
    EXPECT_EQ(a.theta_final, x->theta_final);
    for (std::size_t t = 0; t < a.records.size(); ++t) {
      EXPECT_EQ(a.records[t].value_at_mean, x->records[t].value_at_mean);
      EXPECT_EQ(a.records[t].consensus_error, x->records[t].consensus_error);
      EXPECT_EQ(a.records[t].direction_norm2, x->records[t].direction_norm2);
      EXPECT_EQ(a.records[t].step_norm2, x->records[t].step_norm2);
    }
  }
  o.seed += 1;
  EXPECT_NE(a.theta_final, run_value_propagation(models, comm, theta0, o).theta_final);
}

TEST(ValuePropagation, RecordsAndControlLikeTheOtherBaselines) {
  const auto models = garnet_agents(3);
  const InProcessCommunicator comm(lazy_ring(3));
  const auto o = small_options();
  const std::vector<double> theta0(6, 0.0);
  int progress = 0, seen = 0;
  RunControl ctl;
  ctl.keep_iterates = true;
  ctl.progress = [&](int, int T) { progress += T == o.iterations; };
  ctl.on_iteration = [&](const IterationRecord& r, const IterationState& st) {
    EXPECT_EQ(r.t, seen);
    EXPECT_EQ(st.t, seen);
    EXPECT_EQ(st.d.cols(), 3);
    ++seen;
  };
  const auto run = run_value_propagation_detailed(models, comm, theta0, o, ctl);
  const auto plain = run_value_propagation(models, comm, theta0, o);
  EXPECT_EQ(progress, o.iterations + 1);
  EXPECT_EQ(seen, o.iterations + 1);
  ASSERT_EQ(run.result.theta_history.size(), uz(o.iterations + 1));
  EXPECT_EQ(run.result.theta_final, plain.theta_final);
  ASSERT_EQ(run.residual.size(), uz(o.iterations + 1));
  const auto& r0 = run.result.records[0];
  EXPECT_NEAR(r0.value_at_mean,
              (tabular::value(models.mdps[0], SoftmaxPolicy<double>(models.parametrization, theta0)) +
               tabular::value(models.mdps[1], SoftmaxPolicy<double>(models.parametrization, theta0)) +
               tabular::value(models.mdps[2], SoftmaxPolicy<double>(models.parametrization, theta0))) /
                  3,
              64 * kU * 10);
  for (const auto& r : run.result.records) {
    EXPECT_TRUE(std::isnan(r.tracking_error) && std::isnan(r.tracker_identity_residual) && std::isnan(r.omega_mean) &&
                std::isnan(r.estimator_error) && std::isnan(r.mean_estimator_error));
    EXPECT_TRUE(std::isfinite(r.value_at_mean) && std::isfinite(r.grad_norm2_avg) && std::isfinite(r.consensus_error));
  }
}

TEST(ValuePropagation, LearnsOnATinyGarnetRingAndBrokenVariantsDoNot) {
  const auto models = garnet_agents(3);
  const InProcessCommunicator comm(lazy_ring(3));
  auto o = small_options();
  o.iterations = 300;
  const std::vector<double> theta0(6, 0.0);
  // Learned: the method's own objective improves (the residual falls, J_lambda rises) and the
  // exact V_H of the final policy beats theta^0's.
  const auto learned = [&](const ValuePropagationRun& run) {
    const Eigen::VectorXd th = run.result.theta_final.rowwise().mean(), V = run.value_final.rowwise().mean();
    const auto fin = value_propagation_objective(models, std::vector<double>(th.data(), th.data() + th.size()),
                                                 std::vector<double>(V.data(), V.data() + V.size()), o.entropy_weight);
    const bool finite = std::isfinite(run.residual.back()) && std::isfinite(fin.value);
    return std::array<bool, 4>{finite, run.residual.back() < 0.5 * run.residual.front(),
                               run.regularized_value.back() > run.regularized_value.front() + 0.05,
                               fin.value > run.result.records.front().value_at_mean + 0.05};
  };
  const auto ok = learned(run_value_propagation_detailed(models, comm, theta0, o));
  EXPECT_TRUE(ok[0] && ok[1] && ok[2] && ok[3]) << ok[0] << ok[1] << ok[2] << ok[3];
  // Negative controls: rho descending (the dual step of the wrong sign) lets the residual blow
  // up; theta ascending the saddle function fits V to an ever worse policy (V_H and J_lambda fall).
  o.variant = ValuePropagationVariant::BrokenDualDescent;
  const auto dual = learned(run_value_propagation_detailed(models, comm, theta0, o));
  EXPECT_FALSE(dual[1]);
  o.variant = ValuePropagationVariant::BrokenPolicyAscent;
  const auto policy = learned(run_value_propagation_detailed(models, comm, theta0, o));
  EXPECT_TRUE(policy[0]);
  EXPECT_FALSE(policy[2]);
  EXPECT_FALSE(policy[3]);
  // Adam (constant-size steps: the residual plateaus at the steps' scale instead of falling):
  // V_H and J_lambda rise; the same two broken variants fail.
  o.optimizer = ValuePropagationOptimizer::Adam;
  o.dual_step_size = 0.3;
  o.value_step_size = o.policy_step_size = 0.1;
  o.variant = ValuePropagationVariant::Method;
  const auto adam = learned(run_value_propagation_detailed(models, comm, theta0, o));
  EXPECT_TRUE(adam[0] && adam[2] && adam[3]) << adam[0] << adam[2] << adam[3];
  o.variant = ValuePropagationVariant::BrokenDualDescent;
  const auto adam_dual = run_value_propagation_detailed(models, comm, theta0, o);
  EXPECT_GT(adam_dual.residual.back(), 100 * adam_dual.residual.front());
  EXPECT_FALSE(learned(adam_dual)[3]);
  o.variant = ValuePropagationVariant::BrokenPolicyAscent;
  const auto adam_policy = learned(run_value_propagation_detailed(models, comm, theta0, o));
  EXPECT_FALSE(adam_policy[2] || adam_policy[3]);
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

void expect_rejects(const ValuePropagationOptions& o, const std::string& field, int n = 3) {
  try {
    validate(o, n);
    ADD_FAILURE() << "accepted bad " << field;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_EQ(e.source(), "value_propagation");
  }
}

TEST(ValuePropagation, ValidationNamesEachBadOption) {
  EXPECT_NO_THROW(validate(ValuePropagationOptions{}, 3));  // negative control: the defaults pass
  EXPECT_NO_THROW(validate(small_options(), 1));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    auto o = small_options();
    o.dual_step_size = bad;
    expect_rejects(o, "dual_step_size");
    o = small_options();
    o.value_step_size = bad;
    expect_rejects(o, "value_step_size");
    o = small_options();
    o.policy_step_size = bad;
    expect_rejects(o, "policy_step_size");
    o = small_options();
    o.entropy_weight = bad;
    expect_rejects(o, "entropy_weight");
  }
  auto o = small_options();
  o.batch_size = 0;
  expect_rejects(o, "batch_size");
  o = small_options();
  o.dual_steps = 0;
  expect_rejects(o, "dual_steps");
  o = small_options();
  o.iterations = -1;
  expect_rejects(o, "iterations");
  o = small_options();
  o.threads = 0;
  expect_rejects(o, "threads");
  for (double bad : {-0.1, 1.0, nan}) {
    o = small_options();
    o.adam_beta1 = bad;
    expect_rejects(o, "adam_beta1");
    o = small_options();
    o.adam_beta2 = bad;
    expect_rejects(o, "adam_beta2");
  }
  o = small_options();
  o.adam_epsilon = 0;
  expect_rejects(o, "adam_epsilon");
  expect_rejects(small_options(), "num_agents", 0);
}

TEST(ValuePropagation, RejectsModelsOutsideTheDiscountedSetting) {
  const std::vector<double> theta0(6, 0.0);
  const auto o = small_options();
  auto undiscounted = one_model(tiny(71).with_gamma(1.0));
  const InProcessCommunicator one(Eigen::MatrixXd::Ones(1, 1));
  try {
    run_value_propagation(undiscounted, one, theta0, o);
    ADD_FAILURE() << "accepted gamma = 1";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "gamma");
  }
  EXPECT_THROW(regularized_discounted_values(undiscounted.mdps[0],
                                             SoftmaxPolicy<double>(undiscounted.parametrization, theta0), 0.1),
               InvalidInput);
  EXPECT_THROW(run_value_propagation(garnet_agents(2), InProcessCommunicator(lazy_ring(3)), theta0, o), InvalidInput);
  EXPECT_NO_THROW(run_value_propagation(one_model(tiny(71)), one, theta0, o));  // negative control
}

}  // namespace
}  // namespace mdnpg::core
