// The model group: the modelling identities of Sections 1 and 2.1, evaluated on
// the suite runs' models at a few iterates theta_i^t and, where enumeration is needed, on tiny
// models built here from ctx.seed (Garnet S=3, A=2, branching 2, H=4: 768 trajectories of positive
// probability).
#include "mdnpg/proofs_checks/model_checks.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "registry_common.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {
namespace {

constexpr int kIterates = 3;  // iterates per run (first, middle, last)

std::vector<ModelPoint> all_points(const SuiteContext& ctx) {
  std::vector<ModelPoint> pts;
  for (const auto& r : ctx.runs) {
    auto p = run_points(r, kIterates);
    pts.insert(pts.end(), p.begin(), p.end());
  }
  auto t = tiny_points(ctx.seed, 4);
  pts.insert(pts.end(), t.begin(), t.end());
  return pts;
}

/// A tiny collaborative model (cooperative navigation on a 1x2 grid, 2 agents, H = 2: 4 joint
/// states, 25 joint actions, 40000 trajectories) with its product policy at a random theta.
ModelPoint tiny_coop(std::uint64_t seed, int horizon = 2) {
  tabular::CoopNavOptions c;
  c.rows = 1;
  c.cols = 2;
  c.num_agents = 2;
  c.horizon = horizon;
  c.seed = derive_seed(seed, 7700);
  const auto cm = tabular::cooperative_navigation(c);
  Rng rng(derive_seed(seed, 7701));
  std::vector<double> th(static_cast<std::size_t>(cm.parametrization()->num_params()));
  for (auto& x : th) x = rng.normal();
  return {cm.agent(0), cm.parametrization(), th,
          "tiny coop-nav(1x2, n=2, H=" + std::to_string(horizon) + ", seed=" + std::to_string(c.seed) +
              ") agent 0, product policy, theta ~ N(0,I)"};
}

/// The paper-size cooperative navigation (n = 5 agents, 3x3 grid, H = 20, random starts, per-pair
/// collisions; tabular/factored.hpp): exact without its joint space (9^5 cells x 5^5 actions).
tabular::FactoredModel paper_coop_factored(std::uint64_t seed) {
  tabular::CoopNavOptions c;
  c.rows = c.cols = 3;
  c.num_agents = 5;
  c.start_uniform = true;
  c.collision = tabular::Collision::PerPair;
  c.seed = derive_seed(seed, 7702);
  return tabular::cooperative_navigation_factored(c);
}

using detail::append;
using detail::only_label;

}  // namespace

std::vector<Statement> model_statements() {
  std::vector<Statement> group = {
      {"eq: grad1", "Section 2.1.2, eq. grad1: grad V = E[grad log p(tau) R(tau)]", CheckKind::Identity,
       [](const SuiteContext& ctx) { return check_grad2(all_points(ctx), {0.0}, reinforce_estimator(), "eq: grad1"); }},
      {"eq: grad2", "Section 2.1.2, eq. grad2: E[g_i] = grad V_i for any constant baseline", CheckKind::Identity,
       [](const SuiteContext& ctx) {
         return check_grad2(all_points(ctx), {-2.0, 0.5, 10.0}, reinforce_estimator(), "eq: grad2");
       }},
      {"eq important sampling", "Section 2.1.2, eq. important sampling and the unbiasedness claim before it",
       CheckKind::Identity,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& r : ctx.runs)
           append(all, check_important_sampling(run_pairs(r, kIterates), r.options.baseline, paper_log_weight()));
         for (double step : {0.3, 1.5})
           append(all, check_important_sampling(tiny_pairs(ctx.seed, 3, step), 0.5, paper_log_weight()));
         return all;
       }},
      {"eq important sampling: momentum mean",
       "derived from eq. important sampling and the estimator after it: E[v^{t+1}|F_t] - grad V(theta^{t+1}) = "
       "(1-beta)(v^t - grad V(theta^t))",
       CheckKind::Identity,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& r : ctx.runs) append(all, check_momentum_mean(r, 4, paper_momentum_estimator()));
         append(all, check_momentum_mean(tiny_run(ctx.seed), 6, paper_momentum_estimator()));
         return all;
       }},
      {"opti 1", "Section 2.1.3, eq. opti 1: the PG step theta + eta grad V minimizes the linearized proximal problem",
       CheckKind::Identity,
       [](const SuiteContext& ctx) { return check_opti_1(all_points(ctx), paper_pg_update(), ctx.seed); }},
      {"npg optimization",
       "Section 2.1.3, eqs. penalized KL and npg optimization: KL(p_theta||p_theta+delta) vs delta^T F delta",
       CheckKind::Identity,
       [](const SuiteContext& ctx) { return check_npg_optimization(all_points(ctx), trajectory_fisher(), ctx.seed); }},
      {"eq: npgupdate",
       "Section 2.1.3, eq. npgupdate: grad V in range(F), so theta + eta F^+ grad V solves npg optimization",
       CheckKind::Identity, [](const SuiteContext& ctx) { return check_npg_range(all_points(ctx), nullptr); }},
      {"fim 2", "Section 2.1.3, eq. fim 2: the cross terms of E[(sum psi)(sum psi)^T] vanish", CheckKind::Identity,
       [](const SuiteContext& ctx) {
         auto pts = tiny_points(ctx.seed, 4);
         pts.push_back(tiny_coop(ctx.seed));
         return check_fim_2(pts, false);
       }},
      {"eq limit", "Section 2.1.3, eq. limit: averaged FIM -> stationary FIM", CheckKind::Identity,
       [](const SuiteContext& ctx) { return check_fim_limit(all_points(ctx), nullptr); }},
      {"eq discounted FIM", "Section 2.1.3, eq. discounted FIM and the two equalities after it", CheckKind::Identity,
       [](const SuiteContext& ctx) {
         const auto pts = all_points(ctx);
         auto all = check_discounted_fim(pts, false);
         append(all, check_discounted_fim(pts, true));
         return all;
       }},
      {"lemma: FIM", "Lemma lemma: FIM, eq. lemmafim: block-diagonal FIM of the product policy", CheckKind::Identity,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         auto pts = std::vector<ModelPoint>{tiny_coop(ctx.seed)};
         for (const auto& r : ctx.runs)
           if (r.models.parametrization->kind() == tabular::PolicyKind::ProductSoftmax) {
             auto p = run_points(r, kIterates);
             pts.insert(pts.end(), p.begin(), p.end());
           }
         for (const auto& p : pts) append(all, check_lemma_fim(p, p.param->agent_blocks(), p.param->action_sizes()));
         // The paper's n = 5 cooperative navigation, local-observation product policy, theta ~ N(0, I).
         const auto f = paper_coop_factored(ctx.seed);
         Rng rng(derive_seed(ctx.seed, 7703));
         std::vector<double> th(static_cast<std::size_t>(f.parametrization()->num_params()));
         for (auto& x : th) x = rng.normal();
         append(all, check_lemma_fim_factored(f, f, th, f.name() + ", theta ~ N(0,I)"));
         return all;
       }},
      {"eq: gt", "Section 2.1.1, eq. gt and the dynamic average consensus after it", CheckKind::Identity,
       [](const SuiteContext& ctx) {
         std::vector<CheckResult> all;
         for (const auto& r : ctx.runs)
           append(all, check_gt(gradient_tracking_run(r.models, r.W, r.options.step_size, r.options.iterations,
                                                      r.description.substr(0, r.description.find(", eta=")))));
         return all;
       }},
  };
  // The proof of Lemma lemma: FIM step by step (lemma_fim_steps.cpp), on the tiny cooperative
  // navigation at H = 2 (where the printed exchange of derivative and integral does not follow)
  // and at H = 1 (where it does).
  for (const auto& step : lemma_fim_step_labels()) {
    const std::string label = step.label;
    group.push_back(
        {label, step.reference, CheckKind::Identity, [label](const SuiteContext& ctx) {
           std::vector<CheckResult> mine;
           for (int horizon : {2, 1}) {
             const auto p = tiny_coop(ctx.seed, horizon);
             append(mine,
                    only_label(check_lemma_fim_steps(p, p.param->agent_blocks(), p.param->action_sizes()), label));
           }
           return mine;
         }});
  }
  return group;
}

}  // namespace mdnpg::proofs_checks
