#include "mdnpg/core/mdnpg.hpp"

#include <cmath>
#include <thread>

#include "mdnpg/core/baselines.hpp"
#include "mdnpg/core/conditional_moments.hpp"
#include "mdnpg/core/methods.hpp"
#include "mdnpg/core/run_status.hpp"
#include "mdnpg/core/sampling.hpp"
#include "agent_loop.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/text.hpp"

namespace mdnpg::core {
namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using tabular::SoftmaxPolicy;

using detail::col;
using detail::kNaN;
using detail::parallel_for;
using detail::set_col;

class Runner {
 public:
  Runner(const AgentModels& m, const Communicator& c, const MdnpgOptions& o)
      : m_(m), comm_(c), o_(o), n_(c.num_agents()), d_(m.parametrization->num_params()), local_(c.local_agents()) {
    for (int i = 0; i < n_; ++i) rng_.emplace_back(derive_seed(o.seed, static_cast<std::uint64_t>(i)));
    last_tau_.resize(static_cast<std::size_t>(n_));
    last_on_.resize(static_cast<std::size_t>(n_));
    table_.resize(static_cast<std::size_t>(n_));
    initial_batch_.resize(static_cast<std::size_t>(n_));
  }

  SoftmaxPolicy<double> policy(const MatrixXd& Theta, int i) const {
    return SoftmaxPolicy<double>(m_.parametrization, col(Theta, i));
  }

  /// Exact analysis of agent i's own model at its own copy (gradient and, if needed, Fisher).
  tabular::ExactAnalysis<double> own(const MatrixXd& Theta, int i) const {
    const bool fisher = o_.preconditioner.kind != PreconditionerKind::Identity && !o_.sampled_fisher;
    if (m_.factored) return tabular::analyze_agent(*m_.factored, i, policy(Theta, i), {true, fisher, false});
    return tabular::analyze(m_.mdps[static_cast<std::size_t>(i)], policy(Theta, i), {true, fisher, false});
  }

  /// tau ~ p_i(.|theta) from pi(theta)'s table, on agent i's stream: its MDP, or the factored
  /// model with its reward r_i.
  Trajectory draw(int i, const tabular::PolicyTable<double>& table) {
    auto& rng = rng_[static_cast<std::size_t>(i)];
    if (m_.factored) return sample_trajectory(*m_.factored, i, table, rng);
    return sample_trajectory(m_.mdps[static_cast<std::size_t>(i)], table, rng);
  }

  std::vector<double> precondition(const tabular::ExactAnalysis<double>& an, const SoftmaxPolicy<double>& p,
                                   const std::vector<double>& y, int i) {
    if (o_.preconditioner.kind == PreconditionerKind::Identity) return y;
    if (o_.sampled_fisher) {
      auto& tau = last_tau_[static_cast<std::size_t>(i)];
      if (o_.gradient != GradientSource::Reinforce || tau.actions.empty()) {  // no estimator trajectory: draw one
        tau = draw(i, tabular::policy_table(p));
        return apply_preconditioner(sampled_fisher(tau, p), y, o_.preconditioner);
      }
      // tau_i^t was drawn under theta_i^t = p, and its pi(.|s^h) are those the estimator used.
      return apply_preconditioner(sampled_fisher(tau, p, last_on_[static_cast<std::size_t>(i)]), y, o_.preconditioner);
    }
    if (p.parametrization().kind() == tabular::PolicyKind::TabularSoftmax)
      return apply_preconditioner_tabular(tabular::policy_table(p), an.average_occupancy, y, o_.preconditioner);
    if (p.parametrization().kind() == tabular::PolicyKind::ProductSoftmax)
      return apply_preconditioner_product(p, an.average_occupancy, y, o_.preconditioner);
    return apply_preconditioner(an.fisher, y, o_.preconditioner);
  }

  /// The gradient estimate of agent i at theta_i^t for t = 0 (minibatch B).
  std::vector<double> initial_estimate(const MatrixXd& Theta, int i, const std::vector<double>& exact_grad) {
    if (o_.gradient != GradientSource::Reinforce) return noisy(exact_grad, i);
    const auto p = policy(Theta, i);
    auto& tab = table_[static_cast<std::size_t>(i)];
    tab = tabular::policy_table(p);
    std::vector<double> v(static_cast<std::size_t>(d_), 0.0);
    for (int b = 0; b < o_.batch_size; ++b) {
      auto tau = draw(i, tab);
      auto on = evaluate_on(tau, p, tab);
      auto g = reinforce_gradient(tau, p, on, m_.gamma(), o_.baseline);
      add_entropy_term(g, tau, p, tab, 1.0);
      if (b == 0) {
        last_tau_[static_cast<std::size_t>(i)] = tau;
        last_on_[static_cast<std::size_t>(i)] = std::move(on);
      }
      initial_batch_[static_cast<std::size_t>(i)].push_back(std::move(tau));
      for (std::size_t k = 0; k < v.size(); ++k) v[k] += g[k] / o_.batch_size;
    }
    return v;
  }

  std::vector<double> noisy(std::vector<double> g, int i) {
    if (o_.gradient == GradientSource::ExactPlusNoise)
      for (auto& x : g) x += o_.noise_sigma * rng_[static_cast<std::size_t>(i)].normal();
    return g;
  }

  /// v_i^{t+1} from v_i^t with theta_i^t -> theta_i^{t+1}.
  std::vector<double> next_estimate(const SoftmaxPolicy<double>& p_old, const SoftmaxPolicy<double>& p_new, int i,
                                    const std::vector<double>& v_prev, const std::vector<double>& exact_grad,
                                    double& omega) {
    omega = 1.0;
    if (o_.gradient != GradientSource::Reinforce) return noisy(exact_grad, i);
    auto& tau = last_tau_[static_cast<std::size_t>(i)];
    // table_[i] holds pi(theta_i^t) (drawn from at the previous step): it gives the old policy on
    // the new trajectory, and the new table both the draw and the new policy on it.
    auto& table = table_[static_cast<std::size_t>(i)];
    const tabular::PolicyTable<double> old_table = std::move(table);
    table = tabular::policy_table(p_new);
    tau = draw(i, table);
    auto& on = last_on_[static_cast<std::size_t>(i)];
    on = evaluate_on(tau, p_new, table);
    auto v = momentum_estimate(tau, v_prev, p_old, evaluate_on(tau, p_old, old_table), p_new, on, m_.gamma(),
                               o_.baseline, o_.momentum, o_.importance, &omega);
    // The estimator is linear in g: with g_lambda = g + lambda g_G, v^{t+1} = (the estimate of V above)
    // + lambda (g_G(tau|theta^{t+1}) - (1-beta) omega g_G(tau|theta^t)), omega as used (after clipping).
    add_entropy_term(v, tau, p_new, table, 1.0);
    add_entropy_term(v, tau, p_old, old_table, -(1.0 - o_.momentum) * omega);
    return v;
  }

  /// g += c lambda g_G(tau | p) (baselines.hpp entropy_bonus_gradient), from p's table `tab`
  /// (the one the loop already holds); nothing when lambda = 0.
  void add_entropy_term(std::vector<double>& g, const Trajectory& tau, const SoftmaxPolicy<double>& p,
                        const tabular::PolicyTable<double>& tab, double c) const {
    if (o_.entropy_weight == 0.0) return;
    const auto ge = entropy_bonus_gradient(tau, p, tab, m_.gamma());
    for (std::size_t k = 0; k < g.size(); ++k) g[k] += c * o_.entropy_weight * ge[k];
  }

  /// V(x) and grad V(x) of the global objective (eq. `eq: marl1`, agent_models.hpp).
  GlobalObjective global(const VectorXd& x) const { return global_objective(m_, x); }

  RunResult run(const std::vector<double>& theta0, const RunControl& ctl) {
    RunResult res;
    res.seed = o_.seed;
    const double eta = o_.step_size;
    MatrixXd Theta(d_, n_), V(d_, n_), Y(d_, n_), D(d_, n_), G(d_, n_);  // G: exact grad V_i(theta_i^t)
    for (int i = 0; i < n_; ++i) Theta.col(i) = Eigen::Map<const VectorXd>(theta0.data(), d_);
    // pi(theta_i^t) of each agent, built once per step: the preconditioner at t and the old policy
    // of the step t -> t+1 read it.
    std::vector<SoftmaxPolicy<double>> pol;
    for (int i = 0; i < n_; ++i) pol.push_back(policy(Theta, i));
    std::vector<tabular::ExactAnalysis<double>> an(static_cast<std::size_t>(n_));
    // The exact analysis of each agent's own model at its copy: needed by the algorithm itself for
    // the exact-gradient sources and the exact Fisher; otherwise only by the records (G, for the
    // estimator errors), so it is skipped at the t whose exact fields are not recorded.
    const bool algorithm_needs_analysis =
        o_.gradient != GradientSource::Reinforce ||
        (o_.preconditioner.kind != PreconditionerKind::Identity && !o_.sampled_fisher);
    const auto analyse_all = [&](const MatrixXd& Th, int t) {
      if (!algorithm_needs_analysis && !ctl.exact_at(t, o_.iterations) && !ctl.exact_detail) return;
      parallel_for(local_, o_.threads, [&](int i) {
        an[static_cast<std::size_t>(i)] = own(Th, i);
        set_col(G, i, an[static_cast<std::size_t>(i)].gradient);
      });
      comm_.share(G);  // for the records' estimator errors
    };
    // Initialisation (t = 0): v^0, y^1 = W v^0, d^0 = H^0 y^1, theta^1 = W (theta^0 + eta d^0).
    analyse_all(Theta, 0);
    parallel_for(local_, o_.threads, [&](int i) { set_col(V, i, initial_estimate(Theta, i, col(G, i))); });
    comm_.share(V);
    Y = V;
    comm_.mix(Y);
    std::vector<double> omegas(static_cast<std::size_t>(n_), 1.0);
    for (int t = 0; t <= o_.iterations; ++t) {
      parallel_for(local_, o_.threads, [&](int i) {
        set_col(D, i, precondition(an[static_cast<std::size_t>(i)], pol[static_cast<std::size_t>(i)], col(Y, i), i));
      });
      comm_.share(D);
      MatrixXd Theta_next = Theta + eta * D;
      comm_.mix(Theta_next);
      const MatrixXd omega = as_agent_row(omegas);
      res.status = first_non_finite(t, {{"v^t (gradient estimate)", &V},
                                        {"omega^t (importance weight)", &omega},
                                        {"y^{t+1} (tracker)", &Y},
                                        {"d^t (direction)", &D},
                                        {"theta^{t+1}", &Theta_next}});
      if (res.status.diverged) {
        res.theta_final = Theta;  // theta^t, the last finite iterate
        break;
      }
      auto rec = record(t, Theta, Theta_next, V, Y, D, G, omegas, ctl.exact_at(t, o_.iterations));
      res.status = record_status(rec);
      if (res.status.diverged) {
        res.theta_final = Theta;
        break;
      }
      res.records.push_back(std::move(rec));
      if (ctl.keep_iterates) res.theta_history.push_back(Theta);
      if (ctl.on_iteration) {
        IterationState st{t, Theta, V, Y, D, {}, {}, omegas, {}};
        if (o_.gradient == GradientSource::Reinforce) st.trajectories = last_tau_;
        if (t == 0 && o_.gradient == GradientSource::Reinforce) st.initial_batch = initial_batch_;
        if (ctl.exact_detail) st.exact = detail(Theta, Theta_next, V, Y, G, an);
        ctl.on_iteration(res.records.back(), st);
      }
      if (ctl.progress) ctl.progress(t, o_.iterations);
      if (t == o_.iterations) {
        res.theta_final = Theta_next;
        break;
      }
      // Step t -> t+1: new trajectories at theta^{t+1}, v^{t+1}, y^{t+2}.
      Theta = Theta_next;
      analyse_all(Theta, t + 1);
      MatrixXd V_next(d_, n_);
      parallel_for(local_, o_.threads, [&](int i) {
        auto& p = pol[static_cast<std::size_t>(i)];
        auto p_new = policy(Theta, i);
        set_col(V_next, i, next_estimate(p, p_new, i, col(V, i), col(G, i), omegas[static_cast<std::size_t>(i)]));
        p = std::move(p_new);
      });
      comm_.share(V_next);
      comm_.share(omegas);
      Y = Y + V_next - V;
      comm_.mix(Y);
      V = V_next;
    }
    res.completed_iterations = static_cast<int>(res.records.size());
    return res;
  }

  IterationState::ExactDetail detail(const MatrixXd& Theta, const MatrixXd& Theta_next, const MatrixXd& V,
                                     const MatrixXd& Y, const MatrixXd& G,
                                     const std::vector<tabular::ExactAnalysis<double>>& an) const {
    IterationState::ExactDetail e;
    e.grad_local = G;
    e.grad_global.resize(d_, n_);
    e.agent.resize(n_, kAgentDetailColumns);
    MatrixXd M(d_, n_);
    std::vector<double> trcov(static_cast<std::size_t>(n_));
    const bool moments = o_.gradient == GradientSource::Reinforce && o_.importance.clip == 0;
    parallel_for(n_, o_.threads, [&](int i) {
      e.grad_global.col(i) = global(Theta.col(i)).gradient;
      const auto& mdp = m_.mdps[static_cast<std::size_t>(i)];
      const auto p = policy(Theta, i), p_next = policy(Theta_next, i);
      const auto F = an[static_cast<std::size_t>(i)].fisher.blocks.empty()
                         ? tabular::fisher_information_horizon_averaged(mdp, p)
                         : an[static_cast<std::size_t>(i)].fisher;
      double lmin = INFINITY, lmax = -INFINITY;
      if (F.disjoint) {
        for (const auto& b : F.blocks) {
          const auto k = static_cast<Eigen::Index>(b.index.size());
          const Eigen::SelfAdjointEigenSolver<MatrixXd> es(
              Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(b.matrix.data(),
                                                                                                       k, k),
              Eigen::EigenvaluesOnly);
          lmin = std::min(lmin, es.eigenvalues().minCoeff());
          lmax = std::max(lmax, es.eigenvalues().maxCoeff());
        }
        // Parameters in no block (none for exact Fisher blocks of every state) would add eigenvalue 0.
      } else {
        const auto Fd = F.to_dense();
        const Eigen::SelfAdjointEigenSolver<MatrixXd> es(
            Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(Fd.data(), d_, d_),
            Eigen::EigenvaluesOnly);
        lmin = es.eigenvalues().minCoeff();
        lmax = es.eigenvalues().maxCoeff();
      }
      e.agent(i, 0) = lmin;
      e.agent(i, 1) = lmax;
      e.agent(i, 2) = tabular::reinforce_moments(mdp, p, o_.baseline).variance;
      e.agent(i, 3) = tabular::importance_weight_moment(mdp, p_next, p, 2.0) - 1.0;
      if (moments) {
        const auto cm = momentum_conditional_moments(mdp, p, p_next, col(V, i), o_.momentum, o_.baseline);
        set_col(M, i, cm.mean);
        trcov[static_cast<std::size_t>(i)] = cm.trace_covariance;
        e.agent(i, 4) = cm.trace_covariance;
        e.agent(i, 5) = cm.expected_increment2;
        e.agent(i, 6) = cm.expected_error2;
      } else {
        e.agent(i, 4) = e.agent(i, 5) = e.agent(i, 6) = NAN;
      }
    });
    e.grad_at_mean = global(Theta.rowwise().mean()).gradient;
    e.value_at_mean_next = global(Theta_next.rowwise().mean()).value;
    const auto* W = comm_.mixing_matrix();
    // y^{t+2} = W (y^{t+1} - v^t + v^{t+1}): C = y^{t+1} - v^t, U_i = v_i^{t+1} (B12).
    e.expected_next_tracking_error =
        (moments && W) ? expected_mixed_consensus_error(MatrixXd(*W), Y - V, M, trcov) : NAN;
    return e;
  }

  IterationRecord record(int t, const MatrixXd& Theta, const MatrixXd& Theta_next, const MatrixXd& V, const MatrixXd& Y,
                         const MatrixXd& D, const MatrixXd& G, const std::vector<double>& omegas, bool exact) const {
    IterationRecord r;
    r.t = t;
    r.exact = exact;
    const VectorXd theta_bar = Theta.rowwise().mean();
    if (exact) {
      const auto at_mean = global(theta_bar);
      r.value_at_mean = at_mean.value;
      r.grad_norm2_at_mean = at_mean.gradient.squaredNorm();
      std::vector<double> gn(static_cast<std::size_t>(n_));
      parallel_for(local_, o_.threads,
                   [&](int i) { gn[static_cast<std::size_t>(i)] = global(Theta.col(i)).gradient.squaredNorm(); });
      comm_.share(gn);  // the n global gradients, each computed by the process owning agent i
      for (double x : gn) r.grad_norm2_avg += x / n_;  // summed in agent order: thread-count independent
      r.estimator_error = (V - G).squaredNorm();
      r.mean_estimator_error = (V - G).rowwise().mean().squaredNorm();
    } else {
      r.value_at_mean = r.grad_norm2_at_mean = r.grad_norm2_avg = kNaN;
      r.estimator_error = r.mean_estimator_error = kNaN;
    }
    r.consensus_error = consensus_error(Theta);
    r.tracking_error = consensus_error(Y);
    r.direction_norm2 = D.squaredNorm();
    r.mean_direction_norm2 = D.rowwise().mean().squaredNorm();
    r.step_norm2 = (Theta_next - Theta).squaredNorm();
    r.tracker_identity_residual = (Y.rowwise().mean() - V.rowwise().mean()).cwiseAbs().maxCoeff();
    r.mean_update_identity_residual =
        (Theta_next.rowwise().mean() - theta_bar - o_.step_size * D.rowwise().mean()).cwiseAbs().maxCoeff();
    double om = 0;
    for (double w : omegas) om += w / n_;
    r.omega_mean = om;
    return r;
  }

 private:
  const AgentModels& m_;
  const Communicator& comm_;
  const MdnpgOptions& o_;
  int n_, d_;
  AgentRange local_;  ///< the agents this process computes (Communicator::local_agents())
  std::vector<Rng> rng_;
  std::vector<Trajectory> last_tau_;         ///< tau_i^t, the trajectory behind v_i^t (for the sampled Fisher)
  std::vector<PolicyOnTrajectory> last_on_;  ///< evaluate_on(tau_i^t, theta_i^t), shared with the sampled Fisher
  std::vector<tabular::PolicyTable<double>> table_;     ///< pi(theta_i^t), the table tau_i^t was drawn from
  std::vector<std::vector<Trajectory>> initial_batch_;  ///< {tau_{i,b}^0}
};
}  // namespace

std::pair<int, int> draw_output_index(int num_agents, int T, std::uint64_t seed) {
  Rng rng(derive_seed(seed, 0xFFFFFFFFULL));  // a stream no agent uses
  const auto k = rng.uniform_int(static_cast<std::uint64_t>(num_agents) * static_cast<std::uint64_t>(T + 1));
  return {static_cast<int>(k % static_cast<std::uint64_t>(num_agents)),
          static_cast<int>(k / static_cast<std::uint64_t>(num_agents))};
}

void validate(const MdnpgOptions& o, int num_agents) {
  const std::string src = "mdnpg";
  validate(CommonOptions{.step_size = o.step_size,
                         .iterations = o.iterations,
                         .batch_size = o.batch_size,
                         .baseline = o.baseline,
                         .seed = o.seed,
                         .threads = o.threads},
           src);
  check_option("momentum", o.momentum, src);
  check_option("noise-sigma", o.noise_sigma, src);
  check_option("clip", o.importance.clip, src);
  check_option("entropy-weight", o.entropy_weight, src);
  if (o.entropy_weight != 0.0 && o.gradient != GradientSource::Reinforce)
    throw InvalidInput(src, "entropy-weight (lambda)", "", format_value(o.entropy_weight),
                       "0 unless the gradient source is the REINFORCE estimator (the exact sources ascend V)");
  if (num_agents < 1) throw InvalidInput(src, "num_agents", "", std::to_string(num_agents), ">= 1");
  validate(o.preconditioner);
}

RunResult run_mdnpg(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                    const MdnpgOptions& options, const RunControl& control) {
  validate(options, comm.num_agents());
  return detail::run_mdnpg(models, comm, theta0, options, control);
}

RunResult detail::run_mdnpg(const AgentModels& models, const Communicator& comm, const std::vector<double>& theta0,
                            const MdnpgOptions& options, const RunControl& control) {
  if (comm.num_agents() < 1) throw InvalidInput("mdnpg", "num_agents", "", std::to_string(comm.num_agents()), ">= 1");
  validate_run_inputs("mdnpg", models, theta0, comm.num_agents(), /*factored_ok=*/true);
  if (options.entropy_weight != 0.0 && models.factored)
    throw InvalidInput("mdnpg", "entropy-weight (lambda)", "", format_value(options.entropy_weight),
                       "0 on a factored model (" + models.factored->name() +
                           "): the entropy estimator reads joint-space trajectories");
  if (control.exact_detail && models.factored)
    throw InvalidInput("mdnpg", "exact detail (--trace-level exact)", "", models.factored->name() + " (factored)",
                       "an enumerated model per agent: the moment dynamic programs of the exact detail run on "
                       "TabularMdp models (tabular/exact.hpp)");
  if (control.exact_detail && options.entropy_weight != 0.0)
    throw InvalidInput("mdnpg", "exact detail (--trace-level exact)", "",
                       "entropy weight " + format_value(options.entropy_weight),
                       "entropy weight 0: the moment dynamic programs of the exact detail are those of V's estimator");
  if (control.exact_detail && comm.ranks() > 1)
    throw InvalidInput("mdnpg", "exact detail (--trace-level exact)", "", std::to_string(comm.ranks()) + " processes",
                       "one process: the exact detail reads every agent's own analysis and trajectories");
  Runner r(models, comm, options);
  return r.run(theta0, control);
}

}  // namespace mdnpg::core
