// The built-in instances of `mdnpg check` and of the fixed-instance tests.
#include "mdnpg/core/graph.hpp"
#include "mdnpg/proofs_checks/suite.hpp"
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::proofs_checks {
Eigen::MatrixXd paper_W(const std::string& topology, int n, std::string& description) {
  graph::TopologySpec spec;
  spec.name = topology;
  spec.num_agents = n;
  const auto t = graph::make_topology(spec);
  description = t.description;
  return Eigen::MatrixXd(graph::mixing_matrix(t.graph, graph::parse_weight_scheme(*t.fixed_scheme)));
}

core::AgentModels garnets(int n, const tabular::GarnetOptions& g, std::uint64_t seed, std::uint64_t first_stream) {
  core::AgentModels m;
  for (int i = 0; i < n; ++i) {
    auto gi = g;
    gi.seed = derive_seed(seed, first_stream + static_cast<std::uint64_t>(i));
    m.mdps.push_back(tabular::garnet(gi));
  }
  m.parametrization = tabular::SoftmaxParametrization::tabular(g.num_states, g.num_actions);
  return m;
}

namespace {

std::string params(const core::MdnpgOptions& o) {
  return "eta=" + format_value(o.step_size) + ", beta=" + format_value(o.momentum) +
         ", B=" + std::to_string(o.batch_size) + ", T=" + std::to_string(o.iterations) +
         ", eps=" + format_value(o.preconditioner.damping) + ", seed=" + std::to_string(o.seed);
}

}  // namespace

namespace {
void require_suite_name(const std::string& suite) {
  if (suite != "quick" && suite != "default" && suite != "full")
    throw InvalidInput("options", "--suite", "", suite, "one of quick, default, full");
}
}  // namespace

SuiteContext make_user_suite(const std::string& suite, std::uint64_t seed, const core::AgentModels& models,
                             const Eigen::MatrixXd& W, const std::string& description) {
  require_suite_name(suite);
  SuiteContext ctx;
  ctx.suite = suite;
  ctx.seed = seed;
  core::MdnpgOptions o;
  o.iterations = suite == "quick" ? 8 : suite == "full" ? 60 : 25;
  o.step_size = 0.05;
  o.preconditioner.damping = 0.1;
  o.seed = seed;
  const std::vector<double> theta0(static_cast<std::size_t>(models.parametrization->num_params()), 0.0);
  ctx.runs.push_back(make_run_instance(models, W, o, theta0, description + ", " + params(o)));
  const int R = suite == "quick" ? 8 : suite == "full" ? 100 : 30;
  Ensemble e;
  auto oe = o;
  oe.iterations = suite == "quick" ? 6 : 12;
  e.description = description + ", " + params(oe) + " (root), R=" + std::to_string(R);
  for (int k = 0; k < R; ++k) {
    oe.seed = derive_seed(seed, 1000 + static_cast<std::uint64_t>(k));
    e.runs.push_back(make_run_instance(models, W, oe, theta0, description + ", " + params(oe)));
  }
  ctx.ensembles.push_back(std::move(e));
  return ctx;
}

SuiteContext make_suite(const std::string& suite, std::uint64_t seed) {
  require_suite_name(suite);
  SuiteContext ctx;
  ctx.suite = suite;
  ctx.seed = seed;
  const int T = suite == "quick" ? 8 : suite == "full" ? 60 : 25;
  core::MdnpgOptions o;
  o.iterations = T;
  o.step_size = 0.05;
  o.preconditioner.damping = 0.1;  // the released code's damping; mu_F = 0.1
  o.seed = seed;
  const tabular::GarnetOptions g{.num_states = 6, .num_actions = 3, .branching = 3, .gamma = 0.9, .horizon = 8};
  for (const std::string topo : {"paper-ring", "paper-dense", "paper-bipartite"}) {
    std::string graph_desc;
    const auto W = paper_W(topo, 5, graph_desc);
    ctx.runs.push_back(make_run_instance(garnets(5, g, seed, 100), W, o, std::vector<double>(18, 0.0),
                                         "5 garnets(S=6,A=3,b=3,H=8,gamma=0.9) on " + graph_desc + ", " + params(o)));
  }
  if (suite != "quick") {
    tabular::CoopNavOptions c;
    c.rows = 2;
    c.cols = 2;
    c.num_agents = 2;
    c.horizon = 6;
    c.seed = seed;
    const auto cm = tabular::cooperative_navigation(c);
    core::AgentModels m;
    for (int i = 0; i < 2; ++i) m.mdps.push_back(cm.agent(i));
    m.parametrization = cm.parametrization();
    Eigen::MatrixXd W(2, 2);
    W << 0.5, 0.5, 0.5, 0.5;
    ctx.runs.push_back(
        make_run_instance(m, W, o, std::vector<double>(static_cast<std::size_t>(m.parametrization->num_params()), 0.0),
                          "coop-nav(2x2, n=2, H=6) product policy, complete graph, " + params(o)));
  }
  // Ensembles for the [MC] statements: R independent runs (seeds derive_seed(seed, 1000 + k)) of
  // a small multi-task configuration on the paper's ring.
  const int R = suite == "quick" ? 8 : suite == "full" ? 100 : 30;
  const tabular::GarnetOptions small{.num_states = 4, .num_actions = 2, .branching = 2, .gamma = 0.9, .horizon = 5};
  std::string graph_desc;
  const auto W = paper_W("paper-ring", 5, graph_desc);
  Ensemble e;
  auto oe = o;
  oe.iterations = suite == "quick" ? 6 : 12;
  e.description =
      "5 garnets(S=4,A=2,b=2,H=5,gamma=0.9) on " + graph_desc + ", " + params(oe) + " (root), R=" + std::to_string(R);
  const auto models = garnets(5, small, seed, 100);
  for (int k = 0; k < R; ++k) {
    oe.seed = derive_seed(seed, 1000 + static_cast<std::uint64_t>(k));
    e.runs.push_back(make_run_instance(models, W, oe, std::vector<double>(8, 0.0),
                                       "5 garnets(S=4,A=2,b=2,H=5) on " + graph_desc + ", " + params(oe)));
  }
  ctx.ensembles.push_back(std::move(e));
  return ctx;
}

}  // namespace mdnpg::proofs_checks
