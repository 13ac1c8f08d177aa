// mdnpg run: the agents' models of --env and the communication graph (run_parts.hpp).
#include "mdnpg/tabular/environments.hpp"
#include "mdnpg/tabular/error.hpp"
#include "run_parts.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {

void add_user_input_options(CLI::App& app, verify::ModelSources& models, verify::GraphSource& graph) {
  app.add_option("--mdp", models.mdp_files,
                 "agent i's model, pinned JSON (README.md); repeat once per agent (replaces --env)");
  app.add_option("--cassandra", models.cassandra_files,
                 "agent i's model in Cassandra's format (with --horizon); repeat");
  app.add_option("--models", models.models_list,
                 "a list of the agents' models: {\"models\": [path or {\"cassandra\": path, \"horizon\": H}, ...]}");
  app.add_option("--collaborative", models.collaborative,
                 "one mdnpg-collaborative-1 file: joint actions, per-agent rewards, product policy (README.md)");
  app.add_option("--matrix", graph.matrix_file, "the mixing matrix W as mdnpg graph reads it (replaces --topology)");
  app.add_option("--edges", graph.edges_file, "the graph as an edge list, weighted by --weights (replaces --topology)");
  app.add_flag("--allow-negative", graph.allow_negative, "accept negative entries of a --matrix W");
}

UserInstance load_user_instance(verify::ModelSources sources, const verify::GraphSource& graph, int horizon) {
  if (graph.given() && !sources.given())
    throw InvalidInput("options", "--matrix/--edges", "", "given",
                       "with the agents' models (--mdp, --cassandra, --models, --collaborative)");
  sources.horizon = horizon;
  UserInstance u{verify::load_user_models(sources), {}, "one agent", ""};
  const int n = static_cast<int>(u.models.models.mdps.size());
  if (n == 1 && !graph.given()) {
    u.W.resize(1, 1);
    u.W.insert(0, 0) = 1.0;
    return u;
  }
  if (!graph.given())
    throw InvalidInput(
        "options", "--matrix/--edges", "", "missing",
        "the communication graph of the " + std::to_string(n) + " agents (--matrix W.json or --edges FILE)");
  auto g = verify::load_user_graph(graph, n);
  u.W = std::move(g.W);
  u.graph = g.description + (g.scheme == "given" ? "" : " (" + g.scheme + ")");
  u.graph_digest = g.digest;
  return u;
}

core::AgentModels build_models(const CLI::App& app, RunOptions& o) {
  const bool horizon_given = app.count("--horizon") > 0, rewards_given = app.count("--rewards") > 0;
  if (o.sources.given()) {
    for (const char* flag : {"--env", "--rewards", "--coop-rows", "--coop-cols"})
      if (app.count(flag))
        throw InvalidInput("options", flag, "", "given",
                           "not with the user's models (--mdp/--cassandra/--models/--collaborative)");
    if (horizon_given && o.horizon < 1)
      throw InvalidInput("options", "--horizon", "", std::to_string(o.horizon), "horizon >= 1");
    auto src = o.sources;
    src.horizon = horizon_given ? o.horizon : 0;
    auto u = verify::load_user_models(src);
    const int n = static_cast<int>(u.models.mdps.size());
    if (o.agents != 0 && o.agents != n)
      throw InvalidInput("options", "--agents", "", std::to_string(o.agents),
                         "the number of models given (" + std::to_string(n) + ")");
    o.agents = n;
    o.env = "user";
    o.model_files = u.files;
    return u.models;
  }
  core::AgentModels m;
  if (o.agents == 0) o.agents = o.env == "coop-nav" ? 3 : (o.env == "gridworld" || o.env == "gridworld-unit") ? 1 : 5;
  if (rewards_given && o.env != "gridworld-multitask")
    throw InvalidInput("options", "--rewards", "", printable(o.rewards),
                       "only with --env gridworld-multitask (use gridworld-unit for n = 1)");
  if (horizon_given && o.horizon < 1)
    throw InvalidInput("options", "--horizon", "", std::to_string(o.horizon), "horizon >= 1");
  if (o.env == "coop-nav-factored") {
    // The paper's cooperative navigation with local observations (tabular/factored.hpp): exact at
    // n = 5 and beyond without the joint space; per-pair collisions, random starts.
    tabular::CoopNavOptions c;
    c.num_agents = o.agents;
    c.seed = o.common.seed;
    c.rows = o.coop_rows;
    c.cols = o.coop_cols;
    c.start_uniform = true;
    c.collision = tabular::Collision::PerPair;
    if (horizon_given) c.horizon = o.horizon;
    return core::AgentModels::of(
        std::make_shared<const tabular::FactoredModel>(tabular::cooperative_navigation_factored(c)));
  }
  if (o.env == "gridworld" || o.env == "gridworld-unit") {
    if (o.agents != 1)
      throw InvalidInput("options", "--agents", "", std::to_string(o.agents), "1 for the single-agent gridworld");
    m.mdps = {tabular::gridworld(tabular::gridworld_paper_map(),
                                 o.env == "gridworld" ? tabular::RewardScale::Paper : tabular::RewardScale::Unit)};
    m.parametrization = tabular::SoftmaxParametrization::tabular(100, 4);
  } else if (o.env == "gridworld-multitask") {
    if (o.agents != 5)
      throw InvalidInput("options", "--agents", "", std::to_string(o.agents),
                         "5 for gridworld-multitask (one map per agent)");
    const auto mt =
        tabular::gridworld_multitask(o.rewards == "unit" ? tabular::RewardScale::Unit : tabular::RewardScale::Paper);
    m.mdps = mt.tasks();
    m.parametrization = mt.parametrization();
  } else if (o.env == "garnet-multitask") {
    for (int i = 0; i < o.agents; ++i)
      m.mdps.push_back(tabular::garnet({.num_states = 10,
                                        .num_actions = 3,
                                        .branching = 3,
                                        .gamma = 0.9,
                                        .horizon = 10,
                                        .seed = derive_seed(o.common.seed, 1000 + static_cast<std::uint64_t>(i))}));
    m.parametrization = tabular::SoftmaxParametrization::tabular(10, 3);
  } else if (o.env == "coop-nav") {
    tabular::CoopNavOptions c;
    c.num_agents = o.agents;
    c.seed = o.common.seed;
    c.rows = o.coop_rows;
    c.cols = o.coop_cols;
    const auto cm = tabular::cooperative_navigation(c);
    for (int i = 0; i < cm.num_agents(); ++i) m.mdps.push_back(cm.agent(i));
    m.parametrization = cm.parametrization();
  } else {
    throw InvalidInput(
        "options", "--env", "", printable(o.env),
        "one of gridworld (n = 1), gridworld-unit (n = 1), gridworld-multitask, garnet-multitask, coop-nav, "
        "coop-nav-factored");
  }
  if (horizon_given)
    for (auto& x : m.mdps) x = x.with_horizon(o.horizon);
  return m;
}

RunGraph build_graph(const CLI::App& app, const RunOptions& o, int num_agents) {
  if (o.graph_source.given()) {
    if (app.count("--topology"))
      throw InvalidInput("options", "--topology", "", o.topology, "not with --matrix or --edges (one graph source)");
    if (app.count("--weights") && !o.graph_source.matrix_file.empty())
      throw InvalidInput("options", "--weights", "", o.weights, "not with --matrix (W is given)");
    auto src = o.graph_source;
    src.weights = o.weights;
    auto u = verify::load_user_graph(src, num_agents);
    return {u.description, u.scheme, std::move(u.W)};
  }
  if (o.graph_source.allow_negative)
    throw InvalidInput("options", "--allow-negative", "", "given", "only with --matrix");
  graph::TopologySpec spec;
  spec.name = o.topology;
  spec.num_agents = num_agents;
  spec.seed = o.common.seed;
  const auto topo =
      graph::make_topology(num_agents == 1 ? graph::TopologySpec{.name = "complete", .num_agents = 1} : spec);
  const auto scheme = graph::parse_weight_scheme(topo.fixed_scheme ? *topo.fixed_scheme : o.weights);
  return {topo.description, graph::scheme_name(scheme), graph::mixing_matrix(topo.graph, scheme)};
}

}  // namespace mdnpg::cli
