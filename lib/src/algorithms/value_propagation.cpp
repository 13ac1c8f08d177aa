// Value propagation (value_propagation.hpp): the sampled and exact saddle function of the
// softmax temporal consistency, the exact regularised objective, and the decentralized loop.
#include "mdnpg/core/value_propagation.hpp"

#include "mdnpg/core/run_status.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "agent_loop.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::core {
namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using tabular::SoftmaxPolicy;

const std::string kSource = "value_propagation";

using detail::add_score;
using detail::col;
using detail::kNaN;
using detail::parallel_for;
using detail::set_col;
using detail::uz;
std::vector<double> as_std(const VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

void check_positive(const std::string& field, double x) {
  if (!(std::isfinite(x) && x > 0)) throw InvalidInput(kSource, field, "", format_value(x), "finite and > 0");
}
void check_at_least(const std::string& field, long long x, long long lo) {
  if (x < lo) throw InvalidInput(kSource, field, "", std::to_string(x), ">= " + std::to_string(lo));
}
void check_discounted(const tabular::TabularMdp& mdp) {
  if (!(mdp.gamma() < 1))
    throw InvalidInput(mdp.name(), "gamma", "", format_value(mdp.gamma()), "< 1 (the discounted stationary problem)");
}
void check_size(const std::string& field, std::size_t got, std::size_t want) {
  if (got != want)
    throw InvalidInput(kSource, field, "", "size " + std::to_string(got), "size " + std::to_string(want));
}

void check_models(const AgentModels& models, const std::vector<double>& theta0, int agents) {
  validate_run_inputs(kSource, models, theta0, agents);
  for (std::size_t i = 0; i < models.mdps.size(); ++i) {
    const auto& m = models.mdps[i];
    check_discounted(m);
    if (m.gamma() != models.mdps[0].gamma())
      throw InvalidInput(kSource, "agent model gamma", format_index({static_cast<long long>(i)}),
                         format_value(m.gamma()),
                         "the gamma of agent 0 (" + format_value(models.mdps[0].gamma()) + ")");
  }
}

/// V(x) and grad V(x) of the global V = (1/n) sum_i V_H,i (eq. `eq: marl1`).
std::pair<double, VectorXd> global(const AgentModels& m, const VectorXd& x) {
  const SoftmaxPolicy<double> p(m.parametrization, as_std(x));
  const double n = static_cast<double>(m.mdps.size());
  VectorXd g = VectorXd::Zero(x.size());
  double V = 0;
  for (const auto& mdp : m.mdps) {
    const auto an = tabular::analyze(mdp, p, {true, false, false});
    V += an.value / n;
    g += Eigen::Map<const VectorXd>(an.gradient.data(), static_cast<Eigen::Index>(an.gradient.size())) / n;
  }
  return {V, g};
}

IterationRecord make_record(const AgentModels& m, int t, const MatrixXd& Theta, const MatrixXd& Theta_next,
                            const MatrixXd& D, double alpha, bool exact) {
  IterationRecord r;
  r.t = t;
  r.exact = exact;
  const VectorXd bar = Theta.rowwise().mean();
  r.value_at_mean = r.grad_norm2_at_mean = r.grad_norm2_avg = kNaN;
  if (exact) {  // RunControl::exact_every
    const auto [Vbar, gbar] = global(m, bar);
    r.value_at_mean = Vbar;
    r.grad_norm2_at_mean = gbar.squaredNorm();
    r.grad_norm2_avg = 0;
    for (Eigen::Index i = 0; i < Theta.cols(); ++i)
      r.grad_norm2_avg += global(m, Theta.col(i)).second.squaredNorm() / static_cast<double>(Theta.cols());
  }
  r.consensus_error = consensus_error(Theta);
  r.tracking_error = kNaN;
  r.direction_norm2 = D.squaredNorm();
  r.mean_direction_norm2 = D.rowwise().mean().squaredNorm();
  r.estimator_error = kNaN;
  r.mean_estimator_error = kNaN;
  r.step_norm2 = (Theta_next - Theta).squaredNorm();
  r.tracker_identity_residual = kNaN;
  r.mean_update_identity_residual =
      (Theta_next.rowwise().mean() - bar - alpha * D.rowwise().mean()).cwiseAbs().maxCoeff();
  r.omega_mean = kNaN;
  return r;
}

/// The local step of one block (V, theta or rho; one column per agent) from the gradient G of
/// the loss it descends: -G (SGD) or Adam's -mhat / (sqrt(vhat) + eps), with its own moments
/// per agent and block (the agents' optimisers are local, as in the released code).
class LocalStep {
 public:
  LocalStep(const ValuePropagationOptions& o, Eigen::Index rows, Eigen::Index cols)
      : o_(o), m_(MatrixXd::Zero(rows, cols)), v_(MatrixXd::Zero(rows, cols)) {}
  MatrixXd operator()(const MatrixXd& G) {
    if (o_.optimizer == ValuePropagationOptimizer::Sgd) return -G;
    ++k_;
    m_ = o_.adam_beta1 * m_ + (1 - o_.adam_beta1) * G;
    v_ = o_.adam_beta2 * v_ + (1 - o_.adam_beta2) * G.cwiseAbs2();
    const double c1 = 1 - std::pow(o_.adam_beta1, k_), c2 = 1 - std::pow(o_.adam_beta2, k_);
    return -((m_ / c1).array() / ((v_ / c2).array().sqrt() + o_.adam_epsilon)).matrix();
  }
  /// Adam's running second moment (zero for SGD): it overflows before the step does (G^2).
  const MatrixXd& second_moment() const { return v_; }

 private:
  const ValuePropagationOptions& o_;
  MatrixXd m_, v_;
  int k_ = 0;
};

/// The decentralized loop of value_propagation.hpp; the exact objective only when asked.
ValuePropagationRun run_loop(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                             const ValuePropagationOptions& o, const RunControl& ctl, bool with_objective) {
  check_models(models, theta0, comm.num_agents());
  const int n = comm.num_agents(), d = models.parametrization->num_params();
  const int S = models.parametrization->num_states(), SA = S * models.parametrization->num_actions();
  const double gamma = models.mdps[0].gamma(), lambda = o.entropy_weight;
  const double dual_sign = o.variant == ValuePropagationVariant::BrokenDualDescent ? -1.0 : 1.0;
  const double policy_sign = o.variant == ValuePropagationVariant::BrokenPolicyAscent ? -1.0 : 1.0;
  std::vector<Rng> rng;
  for (int i = 0; i < n; ++i) rng.emplace_back(derive_seed(o.seed, static_cast<std::uint64_t>(i)));
  ValuePropagationRun out;
  MdnpgResult& res = out.result;
  res.seed = o.seed;
  MatrixXd Theta(d, n), V = MatrixXd::Zero(S, n), Rho = MatrixXd::Zero(SA, n), D(d, n), GT(d, n), GV(S, n), GR(SA, n);
  for (int i = 0; i < n; ++i) Theta.col(i) = Eigen::Map<const VectorXd>(theta0.data(), d);
  LocalStep step_theta(o, d, n), step_value(o, S, n), step_dual(o, SA, n);
  std::vector<std::vector<Trajectory>> batch(uz(n));
  std::vector<SoftmaxPolicy<double>> pol;
  for (int i = 0; i < n; ++i) pol.emplace_back(models.parametrization, col(Theta, i));
  const MatrixXd nan = MatrixXd::Constant(d, n, kNaN);
  const AgentRange local = comm.local_agents();
  for (int t = 0; t <= o.iterations; ++t) {
    // B fresh trajectories per agent at theta_i^t.
    parallel_for(local, o.threads, [&](int i) {
      pol[uz(i)] = SoftmaxPolicy<double>(models.parametrization, col(Theta, i));
      const auto tab = tabular::policy_table(pol[uz(i)]);
      auto& b = batch[uz(i)];
      b.clear();
      for (int k = 0; k < o.batch_size; ++k) b.push_back(sample_trajectory(models.mdps[uz(i)], tab, rng[uz(i)]));
    });
    // Dual ascent (the loss -Lhat descended), M times, giving rho^{t+1}.
    for (int m = 0; m < o.dual_steps; ++m) {
      parallel_for(local, o.threads, [&](int i) {
        set_col(GR, i,
                sampled_saddle_gradients(batch[uz(i)], pol[uz(i)], col(V, i), col(Rho, i), gamma, lambda).grad_dual);
      });
      comm.share(GR);
      comm.mix(Rho);
      Rho += o.dual_step_size * step_dual((-dual_sign) * GR);
    }
    // Primal descent at (V^t, theta^t, rho^{t+1}).
    parallel_for(local, o.threads, [&](int i) {
      const auto g = sampled_saddle_gradients(batch[uz(i)], pol[uz(i)], col(V, i), col(Rho, i), gamma, lambda);
      set_col(GV, i, g.grad_value);
      set_col(GT, i, g.grad_theta);
    });
    comm.share(GV);
    comm.share(GT);
    D = step_theta(policy_sign * GT);  // d^t: -grad_theta Lhat (SGD); negated for the broken variant
    MatrixXd V_next = V, Theta_next = Theta;
    comm.mix(V_next);
    V_next += o.value_step_size * step_value(GV);
    comm.mix(Theta_next);
    Theta_next += o.policy_step_size * D;
    res.status = first_non_finite(t, {{"grad_theta Lhat (gradient estimate)", &GT},
                                      {"grad_V Lhat (gradient estimate)", &GV},
                                      {"Adam second moment of theta", &step_theta.second_moment()},
                                      {"Adam second moment of V", &step_value.second_moment()},
                                      {"rho^{t+1} (dual variable)", &Rho},
                                      {"V^{t+1} (value estimate)", &V_next},
                                      {"d^t (direction)", &D},
                                      {"theta^{t+1}", &Theta_next}});
    if (res.status.diverged) break;  // theta_final below is theta^t, the last finite iterate
    auto rec = make_record(models, t, Theta, Theta_next, D, o.policy_step_size, ctl.exact_at(t, o.iterations));
    res.status = record_status(rec);
    if (res.status.diverged) break;
    res.records.push_back(std::move(rec));
    if (with_objective) {
      const auto obj =
          value_propagation_objective(models, as_std(Theta.rowwise().mean()), as_std(V.rowwise().mean()), lambda);
      out.residual.push_back(obj.residual);
      out.regularized_value.push_back(obj.regularized_value);
    }
    if (ctl.keep_iterates) res.theta_history.push_back(Theta);
    if (ctl.on_iteration) ctl.on_iteration(res.records.back(), IterationState{t, Theta, nan, nan, D, {}, {}, {}, {}});
    if (ctl.progress) ctl.progress(t, o.iterations);
    Theta = std::move(Theta_next);
    V = std::move(V_next);
  }
  res.theta_final = Theta;
  res.completed_iterations = static_cast<int>(res.records.size());
  out.value_final = V;
  out.dual_final = Rho;
  return out;
}
}  // namespace

void validate(const ValuePropagationOptions& o, int num_agents) {
  check_positive("dual_step_size (beta)", o.dual_step_size);
  check_positive("value_step_size (alpha_V)", o.value_step_size);
  check_positive("policy_step_size (alpha_theta)", o.policy_step_size);
  check_positive("entropy_weight (lambda)", o.entropy_weight);
  check_at_least("batch_size (B)", o.batch_size, 1);
  check_at_least("dual_steps (M)", o.dual_steps, 1);
  check_at_least("iterations (T)", o.iterations, 0);
  check_at_least("threads", o.threads, 1);
  if (!(o.adam_beta1 >= 0 && o.adam_beta1 < 1))
    throw InvalidInput(kSource, "adam_beta1", "", format_value(o.adam_beta1), "in [0, 1)");
  if (!(o.adam_beta2 >= 0 && o.adam_beta2 < 1))
    throw InvalidInput(kSource, "adam_beta2", "", format_value(o.adam_beta2), "in [0, 1)");
  check_positive("adam_epsilon", o.adam_epsilon);
  check_at_least("num_agents", num_agents, 1);
}

MdnpgResult run_value_propagation(const AgentModels& models, const Communicator& comm,
                                  const std::vector<double>& theta0, const ValuePropagationOptions& options,
                                  const RunControl& control) {
  validate(options, comm.num_agents());
  return run_loop(models, comm, theta0, options, control, false).result;
}

namespace detail {
RunResult run_value_propagation(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                                const ValuePropagationOptions& options, const RunControl& control) {
  if (comm.num_agents() < 1) validate(options, comm.num_agents());  // the one check no option spec makes
  return run_loop(models, comm, theta0, options, control, false).result;
}
}  // namespace detail

ValuePropagationRun run_value_propagation_detailed(const AgentModels& models, const Communicator& comm,
                                                   const std::vector<double>& theta0,
                                                   const ValuePropagationOptions& options, const RunControl& control) {
  validate(options, comm.num_agents());
  return run_loop(models, comm, theta0, options, control, true);
}

// ---------------------------------------------------------------------------------------------
// Building blocks
// ---------------------------------------------------------------------------------------------

SaddleGradients sampled_saddle_gradients(const std::vector<Trajectory>& batch, const SoftmaxPolicy<double>& policy,
                                         const std::vector<double>& V, const std::vector<double>& rho, double gamma,
                                         double lambda) {
  const int S = policy.num_states(), A = policy.num_actions();
  check_size("V", V.size(), uz(S));
  check_size("rho", rho.size(), uz(S) * uz(A));
  const auto tab = tabular::policy_table(policy);
  std::size_t K = 0;
  for (const auto& tau : batch) K += tau.actions.size();
  if (K == 0) throw InvalidInput(kSource, "batch", "", "0 transitions", ">= 1 transition");
  const double invK = 1.0 / static_cast<double>(K);
  SaddleGradients g;
  g.grad_value.assign(uz(S), 0.0);
  g.grad_theta.assign(uz(policy.num_params()), 0.0);
  g.grad_dual.assign(uz(S) * uz(A), 0.0);
  std::vector<double> buf;
  for (const auto& tau : batch)
    for (std::size_t h = 0; h < tau.actions.size(); ++h) {
      const int s = tau.states[h], a = tau.actions[h], s1 = tau.states[h + 1];
      const std::size_t k = uz(s) * uz(A) + uz(a);
      const double r = rho[k];
      const double delta = tau.rewards[h] + gamma * V[uz(s1)] - V[uz(s)] - lambda * tab.log_pi[k];
      g.value += (2 * r * delta - r * r) * invK;
      g.grad_dual[k] += 2 * (delta - r) * invK;
      g.grad_value[uz(s1)] += 2 * r * gamma * invK;
      g.grad_value[uz(s)] -= 2 * r * invK;
      add_score(policy, tab.pi_row(s), s, a, -2 * lambda * r * invK, g.grad_theta, buf);
    }
  return g;
}

std::vector<double> transition_distribution(const tabular::TabularMdp& mdp, const SoftmaxPolicy<double>& policy) {
  const int S = mdp.num_states(), A = mdp.num_actions(), H = mdp.horizon();
  const auto dist = tabular::state_distributions(mdp, policy);
  const auto tab = tabular::policy_table(policy);
  std::vector<double> c(uz(S), 0.0), mu(uz(S) * uz(A));
  for (int h = 0; h < H; ++h)
    for (int s = 0; s < S; ++s) c[uz(s)] += dist[uz(h)][uz(s)];
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) mu[uz(s) * uz(A) + uz(a)] = c[uz(s)] / H * tab.pi_row(s)[a];
  return mu;
}

std::vector<double> expected_consistency_residual(const tabular::TabularMdp& mdp, const SoftmaxPolicy<double>& policy,
                                                  const std::vector<double>& V, double lambda) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  check_size("V", V.size(), uz(S));
  const auto tab = tabular::policy_table(policy);
  std::vector<double> out(uz(S) * uz(A));
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) {
      double q = 0;
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
        q += mdp.probability(k) * (mdp.reward(k) + mdp.gamma() * V[uz(mdp.next_state(k))]);
      const std::size_t j = uz(s) * uz(A) + uz(a);
      out[j] = q - V[uz(s)] - lambda * tab.log_pi[j];
    }
  return out;
}

SaddleGradients exact_saddle_gradients(const tabular::TabularMdp& mdp, const SoftmaxPolicy<double>& policy,
                                       const std::vector<double>& V, const std::vector<double>& rho, double lambda) {
  const int S = mdp.num_states(), A = mdp.num_actions();
  check_size("rho", rho.size(), uz(S) * uz(A));
  const auto mu = transition_distribution(mdp, policy);
  const auto delta = expected_consistency_residual(mdp, policy, V, lambda);
  const auto tab = tabular::policy_table(policy);
  SaddleGradients g;
  g.grad_value.assign(uz(S), 0.0);
  g.grad_theta.assign(uz(policy.num_params()), 0.0);
  g.grad_dual.assign(uz(S) * uz(A), 0.0);
  std::vector<double> buf;
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) {
      const std::size_t j = uz(s) * uz(A) + uz(a);
      if (mu[j] == 0) continue;
      const double r = rho[j], w = mu[j];
      g.value += w * (2 * r * delta[j] - r * r);
      g.grad_dual[j] = 2 * w * (delta[j] - r);
      g.grad_value[uz(s)] -= 2 * w * r;
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
        g.grad_value[uz(mdp.next_state(k))] += 2 * w * r * mdp.gamma() * mdp.probability(k);
      add_score(policy, tab.pi_row(s), s, a, -2 * lambda * w * r, g.grad_theta, buf);
    }
  return g;
}

std::vector<double> regularized_discounted_values(const tabular::TabularMdp& mdp, const SoftmaxPolicy<double>& policy,
                                                  double lambda) {
  check_discounted(mdp);
  const int S = mdp.num_states(), A = mdp.num_actions();
  const auto tab = tabular::policy_table(policy);
  std::vector<Eigen::Triplet<double>> trip;
  VectorXd b = VectorXd::Zero(S);
  for (int s = 0; s < S; ++s) {
    trip.emplace_back(s, s, 1.0);
    double ent = 0;
    for (int a = 0; a < A; ++a) {
      const double p = tab.pi_row(s)[a];
      if (p == 0) continue;
      ent -= p * tab.log_pi_row(s)[a];
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k) {
        b(s) += p * mdp.probability(k) * mdp.reward(k);
        trip.emplace_back(s, mdp.next_state(k), -mdp.gamma() * p * mdp.probability(k));
      }
    }
    b(s) += lambda * ent;
  }
  Eigen::SparseMatrix<double> M(S, S);
  M.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(M);
  if (lu.info() != Eigen::Success) throw std::runtime_error(mdp.name() + ": I - gamma P_pi could not be factorised");
  const VectorXd v = lu.solve(b);
  return as_std(v);
}

SoftOptimum soft_optimum(const tabular::TabularMdp& mdp, double lambda, double tolerance) {
  check_discounted(mdp);
  check_positive("lambda", lambda);
  check_positive("tolerance", tolerance);
  const int S = mdp.num_states(), A = mdp.num_actions();
  const double g = mdp.gamma();
  SoftOptimum o;
  o.value.assign(uz(S), 0.0);
  o.q.assign(uz(S) * uz(A), 0.0);
  std::vector<double> next(uz(S));
  constexpr int kMaxSweeps = 10'000'000;
  for (o.sweeps = 1;; ++o.sweeps) {
    double diff = 0, scale = 1;
    for (int s = 0; s < S; ++s) {
      double mx = -INFINITY;
      for (int a = 0; a < A; ++a) {
        double q = 0;
        for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
          q += mdp.probability(k) * (mdp.reward(k) + g * o.value[uz(mdp.next_state(k))]);
        o.q[uz(s) * uz(A) + uz(a)] = q;
        mx = std::max(mx, q);
      }
      double z = 0;
      for (int a = 0; a < A; ++a) z += std::exp((o.q[uz(s) * uz(A) + uz(a)] - mx) / lambda);
      next[uz(s)] = mx + lambda * std::log(z);
      diff = std::max(diff, std::abs(next[uz(s)] - o.value[uz(s)]));
      scale = std::max(scale, std::abs(next[uz(s)]));
    }
    o.value.swap(next);
    o.error_bound = g / (1 - g) * diff;
    if (o.error_bound <= tolerance * scale || o.sweeps == kMaxSweeps) break;
  }
  // Q* and the logits at the final V*.
  o.logits.resize(o.q.size());
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) {
      double q = 0;
      for (auto k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k)
        q += mdp.probability(k) * (mdp.reward(k) + g * o.value[uz(mdp.next_state(k))]);
      o.q[uz(s) * uz(A) + uz(a)] = q;
      o.logits[uz(s) * uz(A) + uz(a)] = q / lambda;
    }
  for (int s = 0; s < S; ++s) o.regularized_value += mdp.initial_distribution()[uz(s)] * o.value[uz(s)];
  return o;
}

ValuePropagationObjective value_propagation_objective(const AgentModels& models, const std::vector<double>& theta,
                                                      const std::vector<double>& V, double lambda) {
  if (!models.parametrization || models.mdps.empty())
    throw InvalidInput(kSource, "models", "", "empty", "a parametrisation and >= 1 model");
  check_size("theta", theta.size(), uz(models.parametrization->num_params()));
  const SoftmaxPolicy<double> p(models.parametrization, theta);
  const std::size_t SA = uz(p.num_states()) * uz(p.num_actions());
  const double n = static_cast<double>(models.mdps.size());
  std::vector<double> num(SA, 0.0), den(SA, 0.0);
  ValuePropagationObjective out;
  for (const auto& mdp : models.mdps) {
    const auto mu = transition_distribution(mdp, p);
    const auto delta = expected_consistency_residual(mdp, p, V, lambda);
    for (std::size_t j = 0; j < SA; ++j) {
      num[j] += mu[j] * delta[j];
      den[j] += mu[j];
    }
    const auto v = regularized_discounted_values(mdp, p, lambda);
    for (std::size_t s = 0; s < v.size(); ++s) out.regularized_value += mdp.initial_distribution()[s] * v[s] / n;
    out.value += tabular::value(mdp, p) / n;
  }
  out.optimal_dual.assign(SA, 0.0);
  for (std::size_t j = 0; j < SA; ++j)
    if (den[j] > 0) {
      out.optimal_dual[j] = num[j] / den[j];
      out.residual += num[j] * num[j] / den[j] / n;
    }
  return out;
}

}  // namespace mdnpg::core
