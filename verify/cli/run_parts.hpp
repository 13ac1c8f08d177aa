// The pieces of `mdnpg run` (cmd_run.cpp): its options (run_options.cpp: the flags, and the
// algorithms and their options generated from the method registry, mdnpg/core/methods.hpp),
// the models and the mixing matrix (run_models.cpp), and the outputs (run_output.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/core/methods.hpp"
#include "mdnpg/verify/user_inputs.hpp"

namespace mdnpg::cli {

struct RunOptions {
  std::string env = "gridworld-multitask";  // the paper's multi-task experiment (§`sec: multiagent`)
  std::string rewards = "paper";            // paper (raw, up to +-10) or unit ([-1, 1])
  std::string algorithm = "mdnpg";          // a name of the method registry
  std::string topology = "ring";            // the paper's ring (Figure `fig: topology`)
  std::string weights = "uniform";          // 1/(deg + 1): the paper's ring W = (I + A)/3
  int agents = 0;                           // 0: the environment's (paper's n = 5; coop-nav 3; gridworld 1)
  int horizon = 0;                          // not given: the model's (GridWorld H = 100)
  int coop_rows = 3, coop_cols = 3;         // the cooperative-navigation grid (tabular/environments.hpp)
  /// The common flags' values (--step-size, --iterations, --batch, --baseline, --seed, --threads);
  /// a method runs with its own default for a flag not given (MethodEntry::defaults).
  core::CommonOptions common;
  /// Every method option of the registry (not the common ones), by name, default or given.
  core::MethodValues method;
  std::string csv, json_file, trace, trace_level = "summary";
  int exact_every = 1;  ///< --exact-every K: exact record fields at t = 0, K, 2K, ..., T; 0: none (RunControl)
  /// The user's own models and graph (--mdp, --cassandra, --models, --collaborative; --matrix,
  /// --edges), verify/user_inputs.hpp; when given they replace --env and --topology.
  verify::ModelSources sources;
  verify::GraphSource graph_source;
  std::vector<std::string> model_files;  ///< filled by build_models from the user's files
  nlohmann::json spec;                   ///< the run's spec (spec.hpp), in the JSON results
};

/// Registers every flag of `mdnpg run` on `app`, the method options and the algorithms' list
/// (--help) from the registry.
void add_run_options(CLI::App& app, RunOptions& o);
/// The registry's entry for --algorithm (InvalidInput naming --algorithm and every name otherwise).
const core::MethodEntry& run_method_entry(const RunOptions& o);
/// The method configured from the flags: the common flags given (the method's defaults for the
/// others) and the method's own options. Validates every option the method uses, once.
core::ConfiguredMethod configure_run(const CLI::App& app, const RunOptions& o, const core::MethodEntry& entry);

/// The flags that name a model source or a graph source (user files) next to the built-in ones.
void add_user_input_options(CLI::App& app, verify::ModelSources& models, verify::GraphSource& graph);
/// The user's instance of mdnpg check and rate: the models and, for n > 1, the W of --matrix or
/// --edges (required then; W = [1] for one agent). Throws InvalidInput for a graph without models,
/// a missing graph, and every refusal of verify::load_user_models / load_user_graph.
struct UserInstance {
  verify::UserModels models;
  Eigen::SparseMatrix<double, Eigen::RowMajor> W;
  std::string graph;         ///< "W from W.json", "edge list g.txt (metropolis)", "one agent"
  std::string graph_digest;  ///< "path sha256:..." ("" for one agent)
};
UserInstance load_user_instance(verify::ModelSources sources, const verify::GraphSource& graph, int horizon);

/// The agents' models: the user's files when given (o.sources; --env, --rewards, --coop-* then
/// refused, --agents must match), else those of --env (fills in o.agents when 0).
core::AgentModels build_models(const CLI::App& app, RunOptions& o);

/// The communication graph of a run: W, its description and its weight scheme's name.
struct RunGraph {
  std::string description, scheme;
  Eigen::SparseMatrix<double, Eigen::RowMajor> W;
};
/// The user's W (--matrix, --edges with --weights) when given (--topology then refused), else: one
/// agent: W = [1] (single-agent momentum NPG / PG, SRVR-NPG, PPO); otherwise the named graph.
RunGraph build_graph(const CLI::App& app, const RunOptions& o, int num_agents);

/// The complete configuration, recorded in the trace header and in the CSV/JSON outputs: every
/// flag's value (a method option of another method included), the output rule's draw, and the
/// number of processes the agents ran on (`ranks`).
nlohmann::json run_config(const RunOptions& o, const RunGraph& g, int horizon, std::pair<int, int> output_index,
                          int ranks);

/// Writes --json and --csv (if asked) and prints the summary table, the path average of
/// ||grad V||^2 and ||grad V(theta_out)||^2 on `out`.
void write_run_outputs(const RunOptions& o, const nlohmann::json& cfg, const core::RunResult& res,
                       const core::AgentModels& models, const std::vector<double>& theta_out,
                       std::pair<int, int> output_index, std::ostream& out);

}  // namespace mdnpg::cli
