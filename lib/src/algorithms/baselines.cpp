// The baselines of baselines.hpp. Shared pieces: the model/theta0 checks and the common part of
// an IterationRecord (the global objective V = (1/n) sum_i V_i with its exact gradient is
// agent_models.hpp's global_objective).
#include "mdnpg/core/baselines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "agent_loop.hpp"
#include "mdnpg/core/methods.hpp"
#include "mdnpg/core/run_status.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"

namespace mdnpg::core {
namespace {

/// The state a baseline reports per iteration: theta^t, and NaN for v, y, d, which these loops
/// do not have (a trace at level full records them as NaN; level exact is for MDNPG's loop only).
IterationState baseline_state(int t, const Eigen::MatrixXd& Theta) {
  const Eigen::MatrixXd nan =
      Eigen::MatrixXd::Constant(Theta.rows(), Theta.cols(), std::numeric_limits<double>::quiet_NaN());
  return IterationState{t, Theta, nan, nan, nan, {}, {}, {}, {}};
}

/// Records iteration t of a baseline and tells the caller (iterates, trace callback, progress);
/// false, with the status set, if the record is not finite (run_status.hpp): the caller stops.
bool report(RunResult& res, const RunControl& ctl, IterationRecord r, const Eigen::MatrixXd& Theta, int T) {
  res.status = record_status(r);
  if (res.status.diverged) return false;
  res.records.push_back(std::move(r));
  const int t = res.records.back().t;
  if (ctl.keep_iterates) res.theta_history.push_back(Theta);
  if (ctl.on_iteration) ctl.on_iteration(res.records.back(), baseline_state(t, Theta));
  if (ctl.progress) ctl.progress(t, T);
  return true;
}

using Eigen::MatrixXd;
using Eigen::VectorXd;
using tabular::SoftmaxPolicy;

using detail::add_score;
using detail::as_vec;
using detail::col;
using detail::kNaN;
using detail::set_col;

/// The fields every algorithm fills the same way; tracker/omega fields NaN, estimator fields NaN
/// (the caller overwrites those that apply); the exact fields only when `exact`
/// (RunControl::exact_every), NaN otherwise.
IterationRecord common_record(const AgentModels& m, int t, const MatrixXd& Theta, const MatrixXd& Theta_next,
                              const MatrixXd& D, double eta, bool exact) {
  IterationRecord r;
  r.t = t;
  r.exact = exact;
  const VectorXd bar = Theta.rowwise().mean();
  r.value_at_mean = r.grad_norm2_at_mean = r.grad_norm2_avg = kNaN;
  if (exact) {
    const auto at_mean = global_objective(m, bar);
    r.value_at_mean = at_mean.value;
    r.grad_norm2_at_mean = at_mean.gradient.squaredNorm();
    r.grad_norm2_avg = 0;
    for (Eigen::Index i = 0; i < Theta.cols(); ++i)
      r.grad_norm2_avg +=
          global_objective(m, VectorXd(Theta.col(i))).gradient.squaredNorm() / static_cast<double>(Theta.cols());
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
      (Theta_next.rowwise().mean() - bar - eta * D.rowwise().mean()).cwiseAbs().maxCoeff();
  r.omega_mean = kNaN;
  return r;
}

/// out += scale * grad Ent(s) = -scale Phi_s (pi_s o (log pi_s + Ent(s))).
void add_entropy_gradient(const SoftmaxPolicy<double>& p, const tabular::PolicyTable<double>& tab, int s, double scale,
                          std::vector<double>& out) {
  const int A = tab.num_actions;
  const double ent = policy_entropy(tab, s);
  const auto sup = p.parametrization().support(s);
  const auto phi = p.parametrization().local_features(s);
  const std::size_t msz = sup.size();
  for (int a = 0; a < A; ++a) {
    const double pa = tab.pi_row(s)[a];
    if (pa == 0) continue;  // p log p -> 0 and its derivative p (log p + Ent) -> 0
    const double w = -scale * pa * (tab.log_pi_row(s)[a] + ent);
    for (std::size_t j = 0; j < msz; ++j)
      out[static_cast<std::size_t>(sup[j])] += w * phi[static_cast<std::size_t>(a) * msz + j];
  }
}

/// H y for an agent's exact analysis (tabular closed form, else the block solve).
std::vector<double> precondition(const tabular::PolicyTable<double>& tab, const SoftmaxPolicy<double>& p,
                                 const std::vector<double>& occupancy, const tabular::BlockFisher<double>* F,
                                 const std::vector<double>& y, const PreconditionerOptions& o) {
  if (o.kind == PreconditionerKind::Identity) return y;
  if (p.parametrization().kind() == tabular::PolicyKind::TabularSoftmax)
    return apply_preconditioner_tabular(tab, occupancy, y, o);
  return apply_preconditioner(*F, y, o);
}

std::vector<double> reinforce_mean(const tabular::TabularMdp& mdp, const SoftmaxPolicy<double>& p,
                                   const tabular::PolicyTable<double>& tab, int batch, double baseline, Rng& rng) {
  std::vector<double> v(static_cast<std::size_t>(p.num_params()), 0.0);
  for (int b = 0; b < batch; ++b) {
    const auto g = reinforce_gradient(sample_trajectory(mdp, tab, rng), p, mdp.gamma(), baseline);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += g[k] / batch;
  }
  return v;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. Entropy regularization
// ---------------------------------------------------------------------------------------------

double policy_entropy(const tabular::PolicyTable<double>& pi, int s) {
  double e = 0;
  for (int a = 0; a < pi.num_actions; ++a) {
    const double p = pi.pi_row(s)[a];
    if (p > 0) e -= p * pi.log_pi_row(s)[a];
  }
  return e;
}

std::vector<double> entropy_bonus_gradient(const Trajectory& tau, const SoftmaxPolicy<double>& policy, double gamma) {
  return entropy_bonus_gradient(tau, policy, tabular::policy_table(policy), gamma);
}

std::vector<double> entropy_bonus_gradient(const Trajectory& tau, const SoftmaxPolicy<double>& policy,
                                           const tabular::PolicyTable<double>& tab, double gamma) {
  std::vector<double> g(static_cast<std::size_t>(policy.num_params()), 0.0), score(g.size(), 0.0), buf;
  double E = 0, disc = 1;
  for (std::size_t h = 0; h < tau.actions.size(); ++h) {
    const int s = tau.states[h];
    E += disc * policy_entropy(tab, s);
    add_entropy_gradient(policy, tab, s, disc, g);
    add_score(policy, tab.pi_row(s), s, tau.actions[h], 1.0, score, buf);
    disc *= gamma;
  }
  for (std::size_t k = 0; k < g.size(); ++k) g[k] += score[k] * E;
  return g;
}

std::vector<double> entropy_regularized_gradient(const Trajectory& tau, const SoftmaxPolicy<double>& policy,
                                                 double gamma, double baseline, double lambda) {
  auto g = reinforce_gradient(tau, policy, gamma, baseline);
  if (lambda != 0) {
    const auto ge = entropy_bonus_gradient(tau, policy, gamma);
    for (std::size_t k = 0; k < g.size(); ++k) g[k] += lambda * ge[k];
  }
  return g;
}

EntropyRegularizedExact exact_entropy_regularized(const tabular::TabularMdp& mdp, const SoftmaxPolicy<double>& policy,
                                                  double lambda) {
  EntropyRegularizedExact out;
  const auto tab = tabular::policy_table(policy);
  const auto an = tabular::analyze(mdp, policy, {true, false, true});
  out.value = an.value;
  out.value_gradient = an.gradient;
  // The frozen-entropy MDP: reward Ent(s) on every stored entry of row (s, a).
  const int S = mdp.num_states(), A = mdp.num_actions();
  std::vector<double> rew(static_cast<std::size_t>(mdp.num_entries()));
  for (int s = 0; s < S; ++s) {
    const double e = policy_entropy(tab, s);
    for (int a = 0; a < A; ++a)
      for (std::int64_t k = mdp.row_begin(s, a); k < mdp.row_end(s, a); ++k) rew[static_cast<std::size_t>(k)] = e;
  }
  const auto frozen = mdp.with_rewards(std::move(rew), mdp.name() + "+entropy", "entropy bonus");
  const auto fan = tabular::analyze(frozen, policy, {true, false, false});
  out.entropy = fan.value;
  out.entropy_gradient = fan.gradient;
  double disc = 1;
  for (int h = 0; h < mdp.horizon(); ++h) {
    const auto& dh = an.state_distributions[static_cast<std::size_t>(h)];
    for (int s = 0; s < S; ++s)
      if (dh[static_cast<std::size_t>(s)] > 0)
        add_entropy_gradient(policy, tab, s, disc * dh[static_cast<std::size_t>(s)], out.entropy_gradient);
    disc *= mdp.gamma();
  }
  out.regularized_value = out.value + lambda * out.entropy;
  out.regularized_gradient = out.value_gradient;
  for (std::size_t k = 0; k < out.regularized_gradient.size(); ++k)
    out.regularized_gradient[k] += lambda * out.entropy_gradient[k];
  return out;
}

void validate(const EntropyPgOptions& o, int num_agents) {
  const std::string src = "entropy_pg";
  validate(CommonOptions{.step_size = o.step_size,
                         .iterations = o.iterations,
                         .batch_size = o.batch_size,
                         .baseline = o.baseline,
                         .seed = o.seed},
           src);
  check_option("entropy-weight", o.entropy_weight, src);
  if (num_agents < 1) throw InvalidInput(src, "num_agents", "", std::to_string(num_agents), ">= 1");
}

RunResult run_entropy_regularized_pg(const AgentModels& models, const Communicator& comm,
                                     const std::vector<double>& theta0, const EntropyPgOptions& o,
                                     const RunControl& ctl) {
  validate(o, comm.num_agents());
  return detail::run_entropy_regularized_pg(models, comm, theta0, o, ctl);
}

RunResult detail::run_entropy_regularized_pg(const AgentModels& models, const Communicator& comm,
                                             const std::vector<double>& theta0, const EntropyPgOptions& o,
                                             const RunControl& ctl) {
  validate_run_inputs("entropy_pg", models, theta0, comm.num_agents());
  const int n = comm.num_agents(), d = models.parametrization->num_params();
  std::vector<Rng> rng;
  for (int i = 0; i < n; ++i) rng.emplace_back(derive_seed(o.seed, static_cast<std::uint64_t>(i)));
  RunResult res;
  res.seed = o.seed;
  MatrixXd Theta(d, n), G(d, n), Gex(d, n);
  for (int i = 0; i < n; ++i) Theta.col(i) = as_vec(theta0);
  const AgentRange local = comm.local_agents();
  for (int t = 0; t <= o.iterations; ++t) {
    for (int i = local.begin; i < local.end; ++i) {
      const auto& mdp = models.mdps[static_cast<std::size_t>(i)];
      const SoftmaxPolicy<double> p(models.parametrization, col(Theta, i));
      const auto tab = tabular::policy_table(p);
      std::vector<double> g(static_cast<std::size_t>(d), 0.0);
      for (int b = 0; b < o.batch_size; ++b) {
        const auto gb = entropy_regularized_gradient(sample_trajectory(mdp, tab, rng[static_cast<std::size_t>(i)]), p,
                                                     mdp.gamma(), o.baseline, o.entropy_weight);
        for (std::size_t k = 0; k < g.size(); ++k) g[k] += gb[k] / o.batch_size;
      }
      set_col(G, i, g);
      if (ctl.exact_at(t, o.iterations))  // for the records only (RunControl::exact_every)
        set_col(Gex, i, exact_entropy_regularized(mdp, p, o.entropy_weight).regularized_gradient);
    }
    comm.share(G);
    if (ctl.exact_at(t, o.iterations)) comm.share(Gex);
    MatrixXd Theta_next = Theta;
    comm.mix(Theta_next);
    Theta_next += o.step_size * G;
    res.status = first_non_finite(t, {{"g^t (gradient estimate)", &G}, {"theta^{t+1}", &Theta_next}});
    if (res.status.diverged) break;  // theta_final below is theta^t, the last finite iterate
    auto r = common_record(models, t, Theta, Theta_next, G, o.step_size, ctl.exact_at(t, o.iterations));
    if (r.exact) {
      r.estimator_error = (G - Gex).squaredNorm();
      r.mean_estimator_error = (G - Gex).rowwise().mean().squaredNorm();
    }
    if (!report(res, ctl, r, Theta, o.iterations)) break;
    Theta = Theta_next;
  }
  res.theta_final = Theta;
  res.completed_iterations = static_cast<int>(res.records.size());
  return res;
}

// ---------------------------------------------------------------------------------------------
// 2. Centralized exact PG / NPG
// ---------------------------------------------------------------------------------------------

void validate(const CentralizedExactOptions& o) {
  validate(CommonOptions{.step_size = o.step_size, .iterations = o.iterations}, "centralized_exact");
  if (o.method == CentralizedMethod::NaturalPolicyGradient) validate(o.preconditioner);
}

RunResult run_centralized_exact(const AgentModels& models, const std::vector<double>& theta0,
                                const CentralizedExactOptions& o, const RunControl& ctl) {
  validate(o);
  return detail::run_centralized_exact(models, theta0, o, ctl);
}

RunResult detail::run_centralized_exact(const AgentModels& models, const std::vector<double>& theta0,
                                        const CentralizedExactOptions& o, const RunControl& ctl) {
  validate_run_inputs("centralized_exact", models, theta0, -1);
  const int d = models.parametrization->num_params();
  const double n = static_cast<double>(models.mdps.size());
  const bool npg =
      o.method == CentralizedMethod::NaturalPolicyGradient && o.preconditioner.kind != PreconditionerKind::Identity;
  const bool tabular_kind = models.parametrization->kind() == tabular::PolicyKind::TabularSoftmax;
  RunResult res;
  MatrixXd Theta(d, 1);
  Theta.col(0) = as_vec(theta0);
  for (int t = 0; t <= o.iterations; ++t) {
    const SoftmaxPolicy<double> p(models.parametrization, col(Theta, 0));
    const auto tab = tabular::policy_table(p);
    std::vector<double> g(static_cast<std::size_t>(d), 0.0), cbar(static_cast<std::size_t>(p.num_states()), 0.0);
    tabular::BlockFisher<double> Fbar;
    for (std::size_t i = 0; i < models.mdps.size(); ++i) {
      const auto an = tabular::analyze(models.mdps[i], p, {true, npg && !tabular_kind, false});
      for (std::size_t k = 0; k < g.size(); ++k) g[k] += an.gradient[k] / n;
      for (std::size_t s = 0; s < cbar.size(); ++s) cbar[s] += an.average_occupancy[s] / n;
      if (npg && !tabular_kind) {
        // F = (1/n) sum_i F_i: the blocks of every F_i are those of the shared parametrisation, in
        // the same order (one per state), so they are averaged block by block.
        if (i == 0) {
          Fbar = an.fisher;
          for (auto& b : Fbar.blocks)
            for (auto& x : b.matrix) x /= n;
        } else {
          for (std::size_t b = 0; b < Fbar.blocks.size(); ++b)
            for (std::size_t k = 0; k < Fbar.blocks[b].matrix.size(); ++k)
              Fbar.blocks[b].matrix[k] += an.fisher.blocks[b].matrix[k] / n;
        }
      }
    }
    const auto dir = npg ? precondition(tab, p, cbar, &Fbar, g, o.preconditioner) : g;
    const MatrixXd D = as_vec(dir);
    const MatrixXd Theta_next = Theta + o.step_size * D;
    res.status = first_non_finite(t, {{"d^t (direction)", &D}, {"theta^{t+1}", &Theta_next}});
    if (res.status.diverged) break;  // theta_final below is theta^t, the last finite iterate
    auto r = common_record(models, t, Theta, Theta_next, D, o.step_size, ctl.exact_at(t, o.iterations));
    if (r.exact) {
      r.estimator_error = 0;  // the direction uses grad V exactly
      r.mean_estimator_error = 0;
    }
    if (!report(res, ctl, r, Theta, o.iterations)) break;
    Theta = Theta_next;
  }
  res.theta_final = Theta;
  res.completed_iterations = static_cast<int>(res.records.size());
  return res;
}

// ---------------------------------------------------------------------------------------------
// 3. SRVR-NPG
// ---------------------------------------------------------------------------------------------

std::vector<double> srvr_estimate(const std::vector<Trajectory>& batch, const std::vector<double>& v_prev,
                                  const SoftmaxPolicy<double>& theta_prev, const SoftmaxPolicy<double>& theta,
                                  double gamma, double baseline, const ImportanceWeightOptions& iw,
                                  double* mean_omega) {
  std::vector<double> v = v_prev;
  double om_sum = 0;
  const double B = static_cast<double>(batch.size());
  for (const auto& tau : batch) {
    double omega = std::exp(log_importance_weight(tau, theta_prev, theta));
    if (iw.clip > 0) omega = std::min(omega, iw.clip);
    om_sum += omega;
    const auto g_new = reinforce_gradient(tau, theta, gamma, baseline);
    const auto g_old = reinforce_gradient(tau, theta_prev, gamma, baseline);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += (g_new[k] - omega * g_old[k]) / B;
  }
  if (mean_omega) *mean_omega = batch.empty() ? 1.0 : om_sum / B;
  return v;
}

void validate(const SrvrNpgOptions& o) {
  const std::string src = "srvr_npg";
  validate(CommonOptions{.step_size = o.step_size,
                         .iterations = o.iterations,
                         .batch_size = o.minibatch,
                         .baseline = o.baseline,
                         .seed = o.seed},
           src);
  check_option("epoch-length", o.epoch_length, src);
  check_option("reference-batch", o.reference_batch, src);
  check_option("clip", o.importance.clip, src);
  validate(o.preconditioner);
}

RunResult run_srvr_npg(const AgentModels& models, const std::vector<double>& theta0, const SrvrNpgOptions& o,
                       const RunControl& ctl) {
  validate(o);
  return detail::run_srvr_npg(models, theta0, o, ctl);
}

RunResult detail::run_srvr_npg(const AgentModels& models, const std::vector<double>& theta0, const SrvrNpgOptions& o,
                               const RunControl& ctl) {
  validate_run_inputs("srvr_npg", models, theta0, 1);
  const auto& mdp = models.mdps[0];
  const int d = models.parametrization->num_params();
  const bool fisher = o.preconditioner.kind != PreconditionerKind::Identity &&
                      models.parametrization->kind() != tabular::PolicyKind::TabularSoftmax;
  Rng rng(derive_seed(o.seed, 0));
  RunResult res;
  res.seed = o.seed;
  MatrixXd Theta(d, 1);
  Theta.col(0) = as_vec(theta0);
  std::vector<double> v;
  SoftmaxPolicy<double> p_prev(models.parametrization, theta0);
  for (int t = 0; t <= o.iterations; ++t) {
    const SoftmaxPolicy<double> p(models.parametrization, col(Theta, 0));
    const auto tab = tabular::policy_table(p);
    const auto an = tabular::analyze(mdp, p, {true, fisher, false});
    double omega = 1.0;
    if (t % o.epoch_length == 0) {
      v = reinforce_mean(mdp, p, tab, o.reference_batch, o.baseline, rng);
    } else {
      std::vector<Trajectory> batch;
      for (int b = 0; b < o.minibatch; ++b) batch.push_back(sample_trajectory(mdp, tab, rng));
      v = srvr_estimate(batch, v, p_prev, p, mdp.gamma(), o.baseline, o.importance, &omega);
    }
    const MatrixXd D = as_vec(precondition(tab, p, an.average_occupancy, &an.fisher, v, o.preconditioner));
    const MatrixXd Theta_next = Theta + o.step_size * D;
    const MatrixXd estimate = as_vec(v), weight = MatrixXd::Constant(1, 1, omega);
    res.status = first_non_finite(t, {{"v^t (gradient estimate)", &estimate},
                                      {"omega^t (importance weight)", &weight},
                                      {"d^t (direction)", &D},
                                      {"theta^{t+1}", &Theta_next}});
    if (res.status.diverged) break;  // theta_final below is theta^t, the last finite iterate
    auto r = common_record(models, t, Theta, Theta_next, D, o.step_size, ctl.exact_at(t, o.iterations));
    if (r.exact) {
      r.estimator_error = (as_vec(v) - as_vec(an.gradient)).squaredNorm();
      r.mean_estimator_error = r.estimator_error;
    }
    r.omega_mean = omega;
    if (!report(res, ctl, r, Theta, o.iterations)) break;
    p_prev = p;
    Theta = Theta_next;
  }
  res.theta_final = Theta;
  res.completed_iterations = static_cast<int>(res.records.size());
  return res;
}

// ---------------------------------------------------------------------------------------------
// 4. PPO-clip
// ---------------------------------------------------------------------------------------------

std::vector<PpoSample> ppo_samples(const std::vector<Trajectory>& batch, const tabular::PolicyTable<double>& pi_old,
                                   double gamma, PpoBaseline kind, double fixed_baseline) {
  std::vector<PpoSample> out;
  for (const auto& tau : batch) {
    const std::size_t H = tau.actions.size();
    std::vector<double> G(H + 1, 0.0);
    for (std::size_t h = H; h-- > 0;) G[h] = tau.rewards[h] + gamma * G[h + 1];
    for (std::size_t h = 0; h < H; ++h)
      out.push_back({tau.states[h], tau.actions[h], pi_old.log_pi_row(tau.states[h])[tau.actions[h]], G[h]});
  }
  double b = fixed_baseline;
  if (kind == PpoBaseline::BatchMean) {
    b = 0;
    for (const auto& x : out) b += x.advantage;
    if (!out.empty()) b /= static_cast<double>(out.size());
  }
  for (auto& x : out) x.advantage -= b;
  return out;
}

PpoSurrogate ppo_surrogate(const std::vector<PpoSample>& samples, const SoftmaxPolicy<double>& theta, double clip) {
  PpoSurrogate out;
  out.gradient.assign(static_cast<std::size_t>(theta.num_params()), 0.0);
  if (samples.empty()) return out;
  const auto tab = tabular::policy_table(theta);
  const double m = static_cast<double>(samples.size());
  std::vector<double> buf;
  for (const auto& x : samples) {
    const double r = std::exp(tab.log_pi_row(x.state)[x.action] - x.log_pi_old);
    const double rc = std::min(std::max(r, 1.0 - clip), 1.0 + clip);
    out.value += std::min(r * x.advantage, rc * x.advantage) / m;
    const bool clipped = x.advantage >= 0 ? r > 1.0 + clip : r < 1.0 - clip;
    if (clipped) {
      ++out.clipped;
      continue;
    }
    // d r / d theta = r psi(s, a).
    add_score(theta, tab.pi_row(x.state), x.state, x.action, r * x.advantage / m, out.gradient, buf);
  }
  return out;
}

void validate(const PpoOptions& o) {
  const std::string src = "ppo_clip";
  validate(CommonOptions{.step_size = o.step_size, .iterations = o.iterations, .baseline = o.baseline, .seed = o.seed},
           src);
  check_option("ppo-epochs", o.epochs, src);
  check_option("ppo-trajectories", o.num_trajectories, src);
  check_option("ppo-clip", o.clip, src);
}

RunResult run_ppo_clip(const AgentModels& models, const std::vector<double>& theta0, const PpoOptions& o,
                       const RunControl& ctl) {
  validate(o);
  return detail::run_ppo_clip(models, theta0, o, ctl);
}

RunResult detail::run_ppo_clip(const AgentModels& models, const std::vector<double>& theta0, const PpoOptions& o,
                               const RunControl& ctl) {
  validate_run_inputs("ppo_clip", models, theta0, 1);
  const auto& mdp = models.mdps[0];
  const int d = models.parametrization->num_params();
  Rng rng(derive_seed(o.seed, 0));
  RunResult res;
  res.seed = o.seed;
  MatrixXd Theta(d, 1);
  Theta.col(0) = as_vec(theta0);
  for (int t = 0; t <= o.iterations; ++t) {
    const SoftmaxPolicy<double> p_old(models.parametrization, col(Theta, 0));
    const auto tab = tabular::policy_table(p_old);
    std::vector<Trajectory> batch;
    for (int k = 0; k < o.num_trajectories; ++k) batch.push_back(sample_trajectory(mdp, tab, rng));
    const auto samples = ppo_samples(batch, tab, mdp.gamma(), o.baseline_kind, o.baseline);
    std::vector<double> th = col(Theta, 0);
    for (int e = 0; e < o.epochs; ++e) {
      const auto s = ppo_surrogate(samples, SoftmaxPolicy<double>(models.parametrization, th), o.clip);
      for (std::size_t k = 0; k < th.size(); ++k) th[k] += o.step_size * s.gradient[k];
      if (!std::all_of(th.begin(), th.end(), [](double x) { return std::isfinite(x); }))
        break;  // no policy at a non-finite theta: the check of theta^{t+1} below stops the run
    }
    const MatrixXd Theta_next = as_vec(th);
    const MatrixXd D = (Theta_next - Theta) / o.step_size;
    res.status = first_non_finite(t, {{"theta^{t+1}", &Theta_next}});
    if (res.status.diverged) break;  // theta_final below is theta^t, the last finite iterate
    if (!report(res, ctl, common_record(models, t, Theta, Theta_next, D, o.step_size, ctl.exact_at(t, o.iterations)),
                Theta, o.iterations))
      break;
    Theta = Theta_next;
  }
  res.theta_final = Theta;
  res.completed_iterations = static_cast<int>(res.records.size());
  return res;
}

}  // namespace mdnpg::core
