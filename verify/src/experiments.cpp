// The paper's experiments on exact models (experiments.hpp; verify/EXPERIMENTS.md).
#include "mdnpg/verify/experiments.hpp"

#include "mdnpg/core/value_propagation.hpp"

#include "experiments_parts.hpp"

#include <algorithm>
#include <stdexcept>
#include <cstring>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/core/methods.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/exact.hpp"
#include "mdnpg/tabular/random.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/verify/parallel_map.hpp"

namespace mdnpg::verify {
using namespace experiments_internal;

// ---- options ---------------------------------------------------------------------------------

const std::vector<std::string>& experiment_names() {
  static const std::vector<std::string> names = {"multitask_ring", "multitask_dense", "multitask_bipartite",
                                                 "multitask_beta", "single_agent",    "single_agent_mountaincar",
                                                 "coop_nav",       "generalization",  "consensus_tracking",
                                                 "topologies",     "conditions",      "coop_nav_paper"};
  return names;
}

void validate(const ExperimentOptions& o) {
  if (o.seeds < 0 || o.seeds > 1000)
    throw InvalidInput("options", "--seeds", "", std::to_string(o.seeds),
                       "0 (the size's default) or 1 <= seeds <= 1000");
  if (o.threads < 1 || o.threads > 256)
    throw InvalidInput("options", "--threads", "", std::to_string(o.threads), "1 <= threads <= 256");
  if (o.iterations < 0 || o.iterations > 1000000)
    throw InvalidInput("options", "--iterations", "", std::to_string(o.iterations),
                       "0 (the size's T) or 1 <= iterations <= 1000000");
  if (!o.only.empty() &&
      std::find(experiment_names().begin(), experiment_names().end(), o.only) == experiment_names().end()) {
    std::string all;
    for (const auto& n : experiment_names()) all += (all.empty() ? "" : ", ") + n;
    throw InvalidInput("options", "--only", "", o.only, "one of " + all);
  }
}

ExperimentSettings settings_for(const ExperimentOptions& o) {
  ExperimentSettings s;
  if (o.size == ExperimentSize::Paper) {
    s.seeds = 5;  // "five random instances" (captions of `fig: task`, `fig: singleagent1`, `fig: navigation`)
    s.multitask_iterations = 500;
    s.single_agent_iterations = 1000;
    s.coop_iterations = 200;
    s.coop_rows = 3;
    s.coop_cols = 3;
    s.coop_agents = 3;
    s.coop_paper_iterations = 200;
    s.coop_paper_topologies = {"paper-ring", "paper-dense", "paper-bipartite"};
    s.betas = {0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0};
  } else {
    s.seeds = 3;
    s.multitask_iterations = 100;
    s.single_agent_iterations = 300;
    s.coop_iterations = 100;
    s.coop_paper_iterations = 100;
    s.coop_paper_topologies = {"paper-ring", "paper-dense"};
    s.betas = {0.05, 0.2, 0.6, 1.0};
  }
  if (o.seeds > 0) s.seeds = o.seeds;
  if (o.iterations > 0)
    s.multitask_iterations = s.single_agent_iterations = s.coop_iterations = s.coop_paper_iterations = o.iterations;
  return s;
}

// ---- the runner ------------------------------------------------------------------------------

namespace {
/// A run's outcome as bytes (sizes and the doubles' own bits, NaN included) for the processes of
/// mpirun, and back: outcome_from_bytes(outcome_bytes(r)) is r, bit for bit.
std::string outcome_bytes(const RunOutcome& r) {
  std::string b;
  const auto put = [&](const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); };
  for (const auto* v : {&r.values, &r.consensus, &r.tracking, &r.theta_bar}) {
    const std::uint64_t n = v->size();
    put(&n, sizeof n);
    put(v->data(), v->size() * sizeof(double));
  }
  const std::uint64_t n = r.diverged.size();
  put(&n, sizeof n);
  b += r.diverged;
  return b;
}
RunOutcome outcome_from_bytes(const std::string& b, std::size_t& at) {
  const auto take = [&](void* p, std::size_t n) {
    if (n > b.size() - at) throw std::runtime_error("experiments: a process sent a truncated run outcome");
    std::memcpy(p, b.data() + at, n);
    at += n;
  };
  const auto size = [&](std::size_t unit) {
    std::uint64_t n = 0;
    take(&n, sizeof n);
    if (n > (b.size() - at) / unit) throw std::runtime_error("experiments: a process sent a malformed run outcome");
    return static_cast<std::size_t>(n);
  };
  RunOutcome r;
  for (auto* v : {&r.values, &r.consensus, &r.tracking, &r.theta_bar}) {
    v->resize(size(sizeof(double)));
    take(v->data(), v->size() * sizeof(double));
  }
  r.diverged.resize(size(1));
  take(r.diverged.data(), r.diverged.size());
  return r;
}
}  // namespace

struct ExperimentRunner::Impl {
  ExperimentOptions options;
  ExperimentSettings settings;
  std::map<std::string, std::unique_ptr<Setting>> settings_by_key;
  std::map<std::string, RunOutcome> cache;  ///< config_key + "#" + replicate
  const core::ProcessGroup* procs = &core::one_process();
  std::shared_ptr<const tabular::FactoredModel> coop_paper_model;  ///< coop_nav_paper's task, built once

  static constexpr double kEtaGrid = 0.001;  // NOTATION.md "Step size default": learns on the paper-reward GridWorld
  // MDNPG's direction (F + 0.1 I)^-1 y is up to 1/damping = 10 times the gradient's, and at
  // eta = 0.001 it collapses some seeds to a deterministic bad policy; 0.0003 was the best of
  // {0.0001, 0.0003} on three seeds (EXPERIMENTS.md), so MDNPG is also run at this step.
  static constexpr double kEtaGridNpg = 0.0003;
  /// Value propagation's policy step alpha_theta: its default (value_propagation.hpp, from the
  /// sweep on this GridWorld in lib/BASELINES.md).
  static constexpr double kEtaValueProp = 0.03;
  static constexpr double kEtaCoop = 0.003;   // probed {0.003, 0.01} on one seed (EXPERIMENTS.md)
  static constexpr double kBetaMulti = 0.2;   // captions of `fig: task` and `fig: navigation`
  static constexpr double kBetaSingle = 0.6;  // caption of `fig: singleagent1` (GridWorld)
  static constexpr double kBetaCar = 0.8;     // caption of `fig: singleagent1` (MountainCar)
  // Probed eta in {1e-4, 3e-4, 1e-3, 3e-3} (two or three seeds, EXPERIMENTS.md); PPO keeps its 0.01.
  static constexpr double kEtaCar = 0.003;
  /// The setting of `key`, built on first use: "multitask/<topology>", "task/<i>", "single",
  /// "coop/<topology>".
  const Setting* setting(const std::string& key) {
    auto it = settings_by_key.find(key);
    if (it != settings_by_key.end()) return it->second.get();
    auto s = std::make_unique<Setting>();
    s->key = key;
    if (key.rfind("multitask/", 0) == 0) {
      const auto mt = tabular::gridworld_multitask(tabular::RewardScale::Paper);
      s->models.mdps = mt.tasks();
      s->models.parametrization = mt.parametrization();
      s->W = paper_w(key.substr(10), 5);
    } else if (key.rfind("task/", 0) == 0) {
      const int i = std::stoi(key.substr(5));
      const auto mt = tabular::gridworld_multitask(tabular::RewardScale::Paper);
      s->models.mdps = {mt.task(i)};
      s->models.parametrization = mt.parametrization();
      s->W = one_agent();
    } else if (key == "mountaincar") {
      s->models.mdps = {tabular::mountain_car({})};
      s->models.parametrization = tabular::SoftmaxParametrization::tabular(s->models.mdps[0].num_states(), 3);
      s->W = one_agent();
    } else if (key == "single") {
      s->models.mdps = {tabular::gridworld(tabular::gridworld_paper_map(), tabular::RewardScale::Paper)};
      s->models.parametrization = tabular::SoftmaxParametrization::tabular(100, 4);
      s->W = one_agent();
    } else if (key.rfind("coopf/", 0) == 0) {  // coop_nav_paper: the factored model, n = 5, on each topology
      if (!coop_paper_model)
        coop_paper_model = std::make_shared<const tabular::FactoredModel>(
            tabular::cooperative_navigation_factored(coop_paper_options(settings.coop_paper_agents)));
      s->models = core::AgentModels::of(coop_paper_model);
      s->W = paper_w(key.substr(6), coop_paper_model->num_agents());
    } else {  // coop/<topology>
      tabular::CoopNavOptions c;
      c.num_agents = settings.coop_agents;
      c.rows = settings.coop_rows;
      c.cols = settings.coop_cols;
      c.seed = 0;  // landmarks fixed (the environment, not a replicate)
      const auto cm = tabular::cooperative_navigation(c);
      for (int i = 0; i < cm.num_agents(); ++i) s->models.mdps.push_back(cm.agent(i));
      s->models.parametrization = cm.parametrization();
      s->W = paper_w(key.substr(5), c.num_agents);
    }
    const Setting* p = s.get();
    settings_by_key.emplace(key, std::move(s));
    return p;
  }

  /// Runs every spec not yet cached, in parallel over `options.threads` workers (each run on
  /// its own derived stream, so the results do not depend on the count or the order).
  void run_all(const std::vector<RunSpec>& specs, const std::function<void(int, int)>& progress) {
    std::vector<const RunSpec*> todo;
    std::vector<std::string> keys;
    for (const auto& s : specs) {
      auto k = s.config_key() + "#" + std::to_string(s.replicate);
      if (cache.count(k) || std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
      todo.push_back(&s);
      keys.push_back(std::move(k));
    }
    std::vector<RunOutcome> out(todo.size());
    int done = static_cast<int>(specs.size() - todo.size());
    const int total = static_cast<int>(specs.size());
    const auto K = static_cast<std::size_t>(procs->size()), me = static_cast<std::size_t>(procs->rank());
    if (K == 1) {
      parallel_map(
          todo.size(), options.threads, [&](std::size_t i) { out[i] = execute(*todo[i], options.root_seed); },
          [&](std::size_t) {
            if (progress) progress(++done, total);
          });
    } else {  // run i in process i mod K, then every outcome to every process
      std::vector<std::size_t> mine;
      for (std::size_t i = me; i < todo.size(); i += K) mine.push_back(i);
      // A run that throws ends every process (the command's error handling, verify/cli/main.cpp).
      parallel_map(mine.size(), options.threads,
                   [&](std::size_t k) { out[mine[k]] = execute(*todo[mine[k]], options.root_seed); });
      std::string bytes;
      for (std::size_t i : mine) bytes += outcome_bytes(out[i]);
      const auto all = procs->all_gather(bytes);
      for (std::size_t q = 0; q < K; ++q) {
        std::size_t at = 0;
        for (std::size_t i = q; i < todo.size(); i += K) out[i] = outcome_from_bytes(all[q], at);
        if (at != all[q].size())
          throw std::runtime_error("experiments: process " + std::to_string(q) + " sent " +
                                   std::to_string(all[q].size() - at) + " bytes more than its run outcomes");
      }
      done = total;
      if (progress) progress(done, total);
    }
    for (std::size_t i = 0; i < todo.size(); ++i) cache.emplace(keys[i], std::move(out[i]));
  }

  /// Every replicate of every base run (cached runs are not run again).
  void run_replicates(const std::vector<RunSpec>& bases, const std::function<void(int, int)>& progress) {
    std::vector<RunSpec> all;
    for (const auto& b : bases)
      for (auto& r : replicate(b)) all.push_back(r);
    run_all(all, progress);
  }

  /// The learning curves of `bases` (every replicate run first): one series per base, named
  /// name(base), with its runs (for final_summary).
  struct Curves {
    std::vector<json> series;
    std::vector<std::pair<std::string, std::vector<const RunOutcome*>>> runs;
  };
  Curves run_series(const std::vector<RunSpec>& bases, const std::function<std::string(const RunSpec&)>& name,
                    const std::function<void(int, int)>& progress) {
    run_replicates(bases, progress);
    Curves c;
    for (const auto& b : bases) {
      c.runs.emplace_back(name(b), outcomes(b));
      c.series.push_back(series(c.runs.back().first, c.runs.back().second));
    }
    return c;
  }

  std::vector<const RunOutcome*> outcomes(const RunSpec& base) const {
    std::vector<const RunOutcome*> v;
    for (int k = 0; k < settings.seeds; ++k) {
      RunSpec r = base;
      r.replicate = k;
      v.push_back(&cache.at(r.config_key() + "#" + std::to_string(k)));
    }
    return v;
  }
  std::vector<RunSpec> replicate(const RunSpec& base) const {
    std::vector<RunSpec> v;
    for (int k = 0; k < settings.seeds; ++k) {
      v.push_back(base);
      v.back().replicate = k;
    }
    return v;
  }

  std::string common_notes() const {
    std::ostringstream os;
    os << "size " << (options.size == ExperimentSize::Paper ? "paper" : "reduced") << ", seeds " << settings.seeds
       << ", root seed " << options.root_seed << ", theta^0 = 0 (uniform policy) for every agent, B = 1. ";
    return os.str();
  }

  /// A learning-curve figure (x = t); by default y = V(thetabar^t) on a linear axis with the
  /// mean -+ sd band (kBandNote).
  json figure(const std::string& id, const std::string& title, std::vector<json> ser, const std::string& notes,
              const std::string& y_label = "exact V(thetabar^t)", bool log_y = false,
              const char* band_note = kBandNote) const {
    return {{"kind", "figure"},         {"id", id},           {"title", title},
            {"x_label", "iteration t"}, {"y_label", y_label}, {"log_x", false},
            {"log_y", log_y},           {"series", ser},      {"notes", common_notes() + band_note + " " + notes}};
  }

  static std::string final_summary(const std::string& id,
                                   const std::vector<std::pair<std::string, std::vector<const RunOutcome*>>>& curves) {
    std::ostringstream os;
    os << id << ": final mean V over seeds:";
    bool first = true;
    for (const auto& [name, runs] : curves) {
      std::vector<double> v;
      for (const auto* r : runs) v.push_back(r->values.back());
      const Band b = band(v);
      os << (first ? " " : ", ") << name << " " << format_fixed(b.mean) << " (sd " << format_fixed(b.sd) << ")";
      first = false;
    }
    os << " [V(theta^0) = " << format_fixed(curves[0].second[0]->values[0]) << "]";
    return os.str();
  }

  /// Value propagation optimises its own objective, the discounted entropy-regularised value
  /// J_lambda (lib/BASELINES.md), not V_H: the caption gives J_lambda of its final mean policy
  /// (exact, mean over seeds) beside J_lambda(theta^0), so both readings of its curve are visible.
  static std::string value_propagation_note(const Setting& s, const std::vector<const RunOutcome*>& runs) {
    const double lambda = core::ValuePropagationOptions{}.entropy_weight;
    const auto J = [&](const std::vector<double>& theta) {
      const tabular::SoftmaxPolicy<double> pi(s.models.parametrization, theta);
      double j = 0;
      for (const auto& mdp : s.models.mdps) {
        const auto v = core::regularized_discounted_values(mdp, pi, lambda);
        double jm = 0;
        for (int k = 0; k < mdp.num_states(); ++k)
          jm += mdp.initial_distribution()[static_cast<std::size_t>(k)] * v[static_cast<std::size_t>(k)];
        j += jm / static_cast<double>(s.models.mdps.size());
      }
      return j;
    };
    std::vector<double> finals;
    for (const auto* r : runs) finals.push_back(J(r->theta_bar));
    const Band b = band(finals);
    std::ostringstream os;
    os << "Value propagation (Qu et al. 2019; tabular, Adam, dual step 0.3, value step 0.03, policy step "
       << kEtaValueProp << ", lambda " << lambda
       << ") optimises the discounted entropy-regularised value J_lambda, not V_H: its final mean policy has J_lambda "
       << format_fixed(b.mean) << " (sd " << format_fixed(b.sd)
       << ") against J_lambda(theta^0) = " << format_fixed(J(core::initial_parameters(s.models)))
       << "; its curve is the exact V_H of its policies.";
    return os.str();
  }

  // Figures `fig: task_ring` / `fig: task_fc` / `fig: task_bi`.
  ExperimentResult multitask(const std::string& id, const std::string& topology, const std::string& label,
                             const std::function<void(int, int)>& progress) {
    const Setting* s = setting("multitask/" + topology);
    const int T = settings.multitask_iterations;
    std::vector<RunSpec> bases = {{s, &kMdnpg, kEtaGridNpg, kBetaMulti, T, 0},
                                  {s, &kMdnpg, kEtaGrid, kBetaMulti, T, 0},
                                  {s, &kMdpgt, kEtaGrid, kBetaMulti, T, 0},
                                  {s, &kEntropyPg, kEtaGrid, kBetaMulti, T, 0},
                                  {s, &kValuePropagation, kEtaValueProp, kBetaMulti, T, 0}};
    const auto curves = run_series(
        bases, [](const RunSpec& b) { return std::string(b.algorithm->label) + " eta=" + format_general(b.step_size); },
        progress);
    std::ostringstream notes;
    notes << "MDNPG is shown at eta = " << kEtaGridNpg << " (stable) and at the common eta = " << kEtaGrid << ". ";
    notes << "Paper: Figure `" << label
          << "`. Five-map multi-task GridWorld (paper rewards, gamma 0.99, H 100), n = 5, W = the released code's "
          << topology << " matrix; V = (1/5) sum_i V_i. T = " << T << ", eta = " << kEtaGrid
          << " for MDPGT and PG with entropy, beta = " << kBetaMulti
          << " (MDNPG, MDPGT), MDNPG preconditioner (F_sampled + 0.1 I)^-1 with the one-trajectory sampled Fisher, "
          << "entropy weight lambda = 0.01 (DGD form, lib/BASELINES.md). "
          << value_propagation_note(*s, curves.runs.back().second);
    ExperimentResult r;
    r.id = id;
    r.document = figure(id, "Multi-task GridWorld, " + topology + " (exact value)", curves.series, notes.str());
    r.summary = final_summary(id, curves.runs);
    return r;
  }

  // Figure `fig: task_beta`.
  ExperimentResult beta(const std::function<void(int, int)>& progress) {
    const Setting* s = setting("multitask/paper-ring");
    const int T = settings.multitask_iterations;
    std::vector<RunSpec> bases;
    for (double b : settings.betas) bases.push_back({s, &kMdnpg, kEtaGridNpg, b, T, 0});
    const auto curves = run_series(
        bases, [](const RunSpec& b) { return "beta = " + format_fixed(b.momentum, 2); }, progress);
    std::ostringstream notes;
    notes << "Paper: Figure `fig: task_beta`. MDNPG on the multi-task GridWorld, ring (released W), T = " << T
          << ", eta = " << kEtaGridNpg
          << " (MDNPG's stable step, see multitask_ring); beta = 1 is the plain (REINFORCE) estimator without the "
             "SARAH correction.";
    ExperimentResult r;
    r.id = "multitask_beta";
    r.document = figure(r.id, "Influence of beta on MDNPG, multi-task GridWorld, ring", curves.series, notes.str());
    r.summary = final_summary(r.id, curves.runs);
    return r;
  }

  // Figures `fig: gridworld` and `fig: mountaincar` of `fig: singleagent1`.
  ExperimentResult single(bool mountaincar, const std::function<void(int, int)>& progress) {
    const Setting* s = setting(mountaincar ? "mountaincar" : "single");
    const int T = settings.single_agent_iterations;
    const double beta = mountaincar ? kBetaCar : kBetaSingle;
    const double eta = mountaincar ? kEtaCar : kEtaGrid;
    const double eta_ppo = 0.01;
    // MountainCar pays -1 per step, so every return is close to V(theta^0) ~ -85 and REINFORCE
    // with b = 0 is almost pure noise (no method learns at any probed eta). The paper's runs use a
    // learned critic; here the constant baseline of eq. `eq: grad2` is set to the exact value of
    // the initial (uniform) policy, which keeps every estimator unbiased.
    const double b0 = mountaincar ? tabular::value(s->models.mdps[0],
                                                   tabular::SoftmaxPolicy<double>(s->models.parametrization,
                                                                                  core::initial_parameters(s->models)))
                                  : 0.0;
    std::vector<RunSpec> bases = {{s, &kMomentumNpg, eta, beta, T, 0, b0},
                                  {s, &kMomentumPg, eta, beta, T, 0, b0},
                                  {s, &kSrvrNpg, eta, beta, T, 0, b0},
                                  {s, &kPpo, eta_ppo, beta, T, 0}};
    const auto curves = run_series(
        bases, [](const RunSpec& b) { return std::string(b.algorithm->label); }, progress);
    std::ostringstream notes;
    if (mountaincar)
      notes << "Paper: Figure `fig: mountaincar` (of `fig: singleagent1`). MountainCar discretised exactly "
               "(tabular::mountain_car: Gym "
            << "dynamics, 12 x 12 position x velocity bins + an absorbing goal, transitions = fractions of a 4 x 4 "
               "lattice per bin, "
            << "reward -1 per step, gamma 0.99, H 200; the paper uses the continuous task with a Gaussian policy "
               "network), n = 1. ";
    else
      notes << "Paper: Figure `fig: gridworld` (of `fig: singleagent1`). Single-agent 10x10 GridWorld (start uniform "
               "over free cells, "
            << "paper rewards, gamma 0.99, H 100), n = 1. ";
    notes << "T = " << T << ". Momentum NPG / PG: MDNPG / MDPGT with n = 1, beta = " << beta
          << " (the caption's), eta = " << eta << "; SRVR-NPG: eta = " << eta
          << ", m = 10, N = 10, B = 1, exact damped Fisher; PPO-clip: eta = " << eta_ppo
          << ", 10 epochs, 8 trajectories per iteration, eps = 0.2 (lib/BASELINES.md). Samples per iteration differ: "
             "momentum 1, "
          << "SRVR about 1.9, PPO 8.";
    if (mountaincar)
      notes << " Baseline b of eq. `eq: grad2` = V(theta^0) = " << format_fixed(b0)
            << " (exact) for momentum NPG / PG and SRVR-NPG (with b = 0 no "
            << "method learns: the returns are all close to -85); PPO uses its batch-mean baseline.";
    ExperimentResult r;
    r.id = mountaincar ? "single_agent_mountaincar" : "single_agent";
    r.document = figure(
        r.id,
        mountaincar ? "Single-agent MountainCar, discretised (exact value)" : "Single-agent GridWorld (exact value)",
        curves.series, notes.str());
    r.summary = final_summary(r.id, curves.runs);
    return r;
  }

  /// The `conditions` experiment: every MDNPG-loop setting the experiments above run (the same
  /// constants, settings and T), against the Theorem's and the Corollary's conditions.
  ExperimentResult conditions() {
    const double eps = std::get<double>(core::option_spec("damping").default_value);
    const int B = std::get<int>(core::option_spec("batch").default_value);
    std::vector<ConditionCase> cases;
    const auto add = [&](const std::string& experiment, const std::string& name, const Setting* s, double eta,
                         double beta, int T) {
      cases.push_back({experiment, name, s, eta, beta, B, static_cast<double>(T), eps,
                       true});  // kMdnpg, kMomentumNpg: sampled Fisher
    };
    for (const auto& [key, label] : kPaperTopologies) {
      const Setting* s = setting(std::string("multitask/") + key);
      for (double eta : {kEtaGridNpg, kEtaGrid})
        add(std::string("multitask ") + label, "MDNPG eta = " + format_general(eta), s, eta, kBetaMulti,
            settings.multitask_iterations);
    }
    for (double b : settings.betas)
      add("multitask_beta", "MDNPG beta = " + format_general(b), setting("multitask/paper-ring"), kEtaGridNpg, b,
          settings.multitask_iterations);
    add("single_agent", "momentum NPG", setting("single"), kEtaGrid, kBetaSingle, settings.single_agent_iterations);
    add("single_agent_mountaincar", "momentum NPG", setting("mountaincar"), kEtaCar, kBetaCar,
        settings.single_agent_iterations);
    add("coop_nav", "MDNPG", setting("coop/ring"), kEtaCoop, kBetaMulti, settings.coop_iterations);
    return conditions_experiment(cases);
  }

  // Figure `fig: navigation_ring`.
  ExperimentResult coop(const std::function<void(int, int)>& progress) {
    const Setting* s = setting("coop/ring");
    const int T = settings.coop_iterations;
    std::vector<RunSpec> bases = {{s, &kMdnpg, kEtaCoop, kBetaMulti, T, 0},
                                  {s, &kMdpgt, kEtaCoop, kBetaMulti, T, 0},
                                  {s, &kEntropyPg, kEtaCoop, kBetaMulti, T, 0},
                                  {s, &kValuePropagation, kEtaValueProp, kBetaMulti, T, 0}};
    const auto curves = run_series(
        bases, [](const RunSpec& b) { return std::string(b.algorithm->label); }, progress);
    std::ostringstream notes;
    notes << "Paper: Figure `fig: navigation_ring` (collaborative setting, product policy eq. `eq: pi1`). Cooperative "
             "navigation on a "
          << settings.coop_rows << "x" << settings.coop_cols << " grid with n = " << settings.coop_agents
          << " agents (slip 0.1, gamma 0.95, H 20, landmarks from seed 0), ring with weights 1/(deg+1)"
          << (settings.coop_agents == 3 ? " (for n = 3 the ring is the complete graph, W = J/3)" : "") << ". T = " << T
          << ", eta = " << kEtaCoop << ", beta = " << kBetaMulti
          << "; MDNPG uses the sampled per-agent Fisher blocks (Lemma `lemma: FIM`). The paper's 5 agents with "
          << "policies on the joint state are out of reach of exact calculus (9^5 joint cells x 5^5 joint actions); "
          << "coop_nav_paper runs them with local observations, exact by the factored calculus. "
          << value_propagation_note(*s, curves.runs.back().second);
    ExperimentResult r;
    r.id = "coop_nav";
    r.document = figure(r.id, "Cooperative navigation (exact team value)", curves.series, notes.str());
    r.summary = final_summary(r.id, curves.runs);
    return r;
  }

  /// The task of coop_nav_paper: the paper's reward -distance - sum of collisions (per pair),
  /// random starts ("each agent at a randomly initialized location"), landmarks from seed 0.
  static tabular::CoopNavOptions coop_paper_options(int n) {
    tabular::CoopNavOptions c;
    c.num_agents = n;
    c.rows = c.cols = 3;
    c.start_uniform = true;
    c.collision = tabular::Collision::PerPair;
    c.seed = 0;
    return c;
  }

  // Figures `fig: navigation_ring`, `fig: navigation_fc`, `fig: navigation_bi` at n = 5.
  ExperimentResult coop_paper(const std::function<void(int, int)>& progress) {
    const int T = settings.coop_paper_iterations;
    std::vector<RunSpec> bases;
    for (const auto& topo : settings.coop_paper_topologies)
      for (const Algorithm* a : {&kMdnpg, &kMdpgt})
        bases.push_back({setting("coopf/" + topo), a, kEtaCoop, kBetaMulti, T, 0});
    const auto label = [](const std::string& key) {
      for (const auto& [k, l] : kPaperTopologies)
        if (key == std::string("coopf/") + k) return std::string(l);
      return key;
    };
    const auto curves = run_series(
        bases, [&](const RunSpec& b) { return std::string(b.algorithm->label) + ", " + label(b.setting->key); },
        progress);
    const auto c = coop_paper_options(settings.coop_paper_agents);
    std::ostringstream notes;
    notes << "Paper: Figures `fig: navigation_ring`, `fig: navigation_fc`, `fig: navigation_bi` at the paper's n = "
          << c.num_agents << " agents. Cooperative navigation on a " << c.rows << "x" << c.cols
          << " grid (slip 0.1, gamma 0.95, H 20, random starts, landmarks from seed 0), reward -0.5 distance / max "
             "distance - 0.5/(n-1) per agent in the same cell (the paper's -distance - sum of collisions, scaled to "
             "[-1, 0]). Deviation: each agent's policy sees its own cell (pi_i(a_i|s_i)), where the paper's sees the "
             "joint state; with it the exact value, gradient and Fisher blocks are sums over single agents and "
             "pairs (tabular/factored.hpp), so n = 5 (9^5 joint cells x 5^5 joint actions) is exact. "
          << "T = " << T << ", eta = " << kEtaCoop << ", beta = " << kBetaMulti
          << "; MDNPG uses the sampled Fisher. PG with entropy and value propagation run on enumerated models only "
             "(coop_nav, n = "
          << settings.coop_agents << ").";
    ExperimentResult r;
    r.id = "coop_nav_paper";
    r.document = figure(r.id, "Cooperative navigation, n = 5 (exact team value, factored)", curves.series, notes.str());
    r.summary = final_summary(r.id, curves.runs);
    return r;
  }

  // Table `tab: task`.
  ExperimentResult table(const std::function<void(int, int)>& progress) {
    const int T = settings.multitask_iterations;
    const Setting* ring = setting("multitask/paper-ring");
    std::vector<std::pair<std::string, RunSpec>> rows;
    for (int i = 0; i < 5; ++i)
      rows.emplace_back("Agent " + std::to_string(i + 1),
                        RunSpec{setting("task/" + std::to_string(i)), &kMomentumNpg, kEtaGridNpg, kBetaMulti, T, 0});
    rows.emplace_back("MDNPG eta=0.0003", RunSpec{ring, &kMdnpg, kEtaGridNpg, kBetaMulti, T, 0});
    rows.emplace_back("MDNPG eta=0.001", RunSpec{ring, &kMdnpg, kEtaGrid, kBetaMulti, T, 0});
    rows.emplace_back("MDPGT", RunSpec{ring, &kMdpgt, kEtaGrid, kBetaMulti, T, 0});
    rows.emplace_back("PG with entropy", RunSpec{ring, &kEntropyPg, kEtaGrid, kBetaMulti, T, 0});
    std::vector<RunSpec> bases;
    for (const auto& row : rows) bases.push_back(row.second);
    run_replicates(bases, progress);
    const auto& grids = ring->models.mdps;
    ExperimentResult r;
    r.id = "generalization";
    json doc_rows = json::array();
    std::ostringstream summary;
    summary << r.id << ": Sum over grids of the exact value (mean over seeds):";
    for (const auto& [name, b] : rows) {
      const auto runs = outcomes(b);
      json row = json::array({name});
      std::vector<double> sums(runs.size(), 0.0);
      for (std::size_t j = 0; j < grids.size(); ++j) {
        std::vector<double> v;
        for (std::size_t k = 0; k < runs.size(); ++k) {
          const tabular::SoftmaxPolicy<double> pol(ring->models.parametrization, runs[k]->theta_bar);
          v.push_back(tabular::value(grids[j], pol));
          sums[k] += v.back();
        }
        row.push_back(band(v).mean);
      }
      const Band bs = band(sums);
      row.push_back(bs.mean);
      row.push_back(bs.sd);
      doc_rows.push_back(row);
      for (const auto* o : runs) r.policies[name].push_back(o->theta_bar);
      summary << " " << name << " " << format_fixed(bs.mean, 2) << ";";
    }
    std::ostringstream notes;
    notes << common_notes()
          << "Paper: Table `tab: task`. Entry (row, Grid j) = exact V_j of the row's learned policy on grid j (tabular "
             "DP, "
          << "instead of the paper's average over 100 sampled trajectories), mean over seeds; Sum = sum over the five "
             "grids (mean), "
          << "Sum sd = its sample standard deviation over seeds. Learned policy = softmax(thetabar^{T+1}), the mean "
             "over agents of the "
          << "final iterate (the released code keeps the last iterate). Agent i: single-agent MDNPG (momentum NPG, n = "
             "1, eta = "
          << kEtaGridNpg << ") on grid i; "
          << "MDNPG, MDPGT, PG with entropy: the ring runs of multitask_ring (same seeds, same policies). T = " << T
          << ", eta = " << kEtaGrid << " (and " << kEtaGridNpg << " for the first MDNPG row)"
          << ", beta = " << kBetaMulti << ". Grids are the paper-reward maps (gamma 0.99, H 100).";
    r.document = {{"kind", "table"},
                  {"id", r.id},
                  {"title", "Generalization: exact value of each learned policy on each grid"},
                  {"columns", {"policy", "Grid 1", "Grid 2", "Grid 3", "Grid 4", "Grid 5", "Sum", "Sum sd"}},
                  {"rows", doc_rows},
                  {"notes", notes.str()}};
    r.summary = summary.str();
    return r;
  }
  // The consensus error ||theta^t - 1 (x) thetabar^t||^2 (Lemma `errorX`) and the tracking
  // error ||y^{t+1} - 1 (x) ybar^{t+1}||^2 (Lemma `lemma tracking`) of MDNPG against t, on the
  // three topologies of the multi-task experiments (the same runs as multitask_*).
  ExperimentResult consensus_tracking(const std::function<void(int, int)>& progress) {
    const int T = settings.multitask_iterations;
    std::vector<RunSpec> bases;
    std::vector<std::string> names;
    for (const auto& [key, label] : kPaperTopologies) {
      const Setting* s = setting(std::string("multitask/") + key);
      bases.push_back({s, &kMdnpg, kEtaGridNpg, kBetaMulti, T, 0});
      const double rho = graph::spectral_analysis(s->W).rho.value;
      names.push_back(std::string(label) + " (rho = " + format_fixed(rho, 3) + ")");
    }
    run_replicates(bases, progress);
    std::vector<json> cons, track;
    std::ostringstream summary;
    summary << "consensus_tracking: final mean errors (consensus, tracking):";
    for (std::size_t k = 0; k < bases.size(); ++k) {
      const auto runs = outcomes(bases[k]);
      cons.push_back(series(names[k], runs, &RunOutcome::consensus, BandKind::MinMax));
      track.push_back(series(names[k], runs, &RunOutcome::tracking, BandKind::MinMax));
      std::vector<double> c, y;
      for (const auto* r : runs) {
        c.push_back(r->consensus.back());
        y.push_back(r->tracking.back());
      }
      summary << " " << kPaperTopologies[k].second << " " << std::scientific << std::setprecision(2) << band(c).mean
              << ", " << band(y).mean << std::defaultfloat << ";";
    }
    std::ostringstream notes;
    notes << "MDNPG on the five-map multi-task GridWorld (n = 5, the released W of each topology), eta = "
          << kEtaGridNpg << ", beta = " << kBetaMulti << ", T = " << T
          << ": the runs of multitask_ring / multitask_dense / multitask_bipartite. "
          << "Both errors are exact functions of the iterates (no estimate). theta^0 is the same for every agent, so "
             "the consensus "
          << "error at t = 0 is exactly 0 and is not drawn on the log axis. rho = ||W - 11^T/n||_2 (eq. `def rho`); "
             "the lemmas "
          << "contract the errors by (1 + rho^2)/2 and (3 + rho^2)/4 per step, so a smaller rho gives lower curves; on "
             "the fully "
          << "connected W = J/n (rho = 0) both errors are rounding only.";
    const char* band_note =
        "y on a log axis, mean over seeds; band = min-max envelope over seeds (values <= 0 are not drawn).";
    ExperimentResult r;
    r.id = "consensus_tracking";
    r.document = json::array(
        {figure("consensus_error", "Consensus error ||theta^t - 1 (x) thetabar^t||^2 of MDNPG (Lemma errorX)", cons,
                notes.str(), "||theta^t - 1 (x) thetabar^t||^2", true, band_note),
         figure("tracking_error", "Tracking error ||y^(t+1) - 1 (x) ybar^(t+1)||^2 of MDNPG (Lemma lemma tracking)",
                track, notes.str(), "||y^(t+1) - 1 (x) ybar^(t+1)||^2", true, band_note)});
    r.summary = summary.str();
    return r;
  }
};

ExperimentRunner::ExperimentRunner(ExperimentOptions options, const core::ProcessGroup& procs)
    : impl_(std::make_unique<Impl>()) {
  validate(options);
  impl_->procs = &procs;
  impl_->options = std::move(options);
  impl_->settings = settings_for(impl_->options);
}
ExperimentRunner::~ExperimentRunner() = default;
const ExperimentSettings& ExperimentRunner::settings() const { return impl_->settings; }

ExperimentResult ExperimentRunner::run(const std::string& name, const std::function<void(int, int)>& progress) {
  if (name == "multitask_ring") return impl_->multitask(name, "paper-ring", "fig: task_ring", progress);
  if (name == "multitask_dense") return impl_->multitask(name, "paper-dense", "fig: task_fc", progress);
  if (name == "multitask_bipartite") return impl_->multitask(name, "paper-bipartite", "fig: task_bi", progress);
  if (name == "multitask_beta") return impl_->beta(progress);
  if (name == "single_agent") return impl_->single(false, progress);
  if (name == "single_agent_mountaincar") return impl_->single(true, progress);
  if (name == "coop_nav") return impl_->coop(progress);
  if (name == "coop_nav_paper") return impl_->coop_paper(progress);
  if (name == "generalization") return impl_->table(progress);
  if (name == "consensus_tracking") return impl_->consensus_tracking(progress);
  if (name == "topologies") return topologies_experiment();
  if (name == "conditions") return impl_->conditions();
  throw InvalidInput("options", "--only", "", name, "a name of experiment_names()");
}

}  // namespace mdnpg::verify
