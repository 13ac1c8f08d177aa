// The user's own instance: the agents' models and the communication graph from files, for every
// command that runs the algorithms (mdnpg run, check, rate). One loader, so that the three
// commands accept the same files and refuse the same mistakes with the same messages (exit 2
// naming the file, field, index, value and the violated constraint, as mdnpg exact does).
//
// Models (exactly one source):
//   --mdp FILE ...            agent i's model in the pinned JSON format (dense or sparse form)
//   --cassandra FILE ...      agent i's model in Cassandra's format (with --horizon H)
//   --models LIST.json        {"models": [entry, ...]}: an entry is a path to a pinned JSON model
//                             or {"cassandra": path, "horizon": H}; paths relative to LIST.json
//   --collaborative FILE      one mdnpg-collaborative-1 file (tabular/model_io.hpp): joint actions,
//                             per-agent rewards, the product softmax policy
// The agents share one policy parameter theta (Algorithm 1 averages the agents' copies), so every
// model has the S and A of the first. Graph (exactly one source, n = the number of models):
//   --matrix W.json           W as mdnpg graph reads it ({"W"}, the sparse layout, connectivity)
//   --edges FILE              an edge list with a weight scheme (--weights)
#pragma once

#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "mdnpg/core/agent_models.hpp"

namespace mdnpg::verify {

struct ModelSources {
  std::vector<std::string> mdp_files;
  std::vector<std::string> cassandra_files;
  std::string models_list;
  std::string collaborative;
  int horizon = 0;  ///< --horizon H; required with --cassandra; otherwise overrides every model's (0: not given)
  /// True when any model file was given (the built-in --env is then not used).
  bool given() const;
};

/// One entry of a --models list: the model file (resolved against the list's folder) and, for a
/// Cassandra file, its horizon (0: a pinned JSON model).
struct ModelListEntry {
  std::string path;
  int cassandra_horizon = 0;
};
/// The entries of a --models list file (InvalidInput naming the list, the entry and the constraint).
std::vector<ModelListEntry> read_models_list(const std::string& path);

struct UserModels {
  core::AgentModels models;
  std::vector<std::string> files;  ///< the file behind each agent's model (the collaborative file n times)
  std::string description;         ///< e.g. "3 models (a.json, b.json, c.json)"
  /// "path sha256:<64 hex>" of every file read (the list file of --models first), for the
  /// fingerprints and specs that must refuse a changed file.
  std::vector<std::string> digests;
};

/// The agents' models. Throws InvalidInput for no source or more than one, an unreadable or
/// invalid file, or models whose S or A differ from the first's.
UserModels load_user_models(const ModelSources& sources);

struct GraphSource {
  std::string matrix_file;
  std::string edges_file;
  std::string weights = "uniform";  ///< weight scheme for --edges (mdnpg graph --help lists them)
  bool allow_negative = false;      ///< accept negative entries of a --matrix W
  bool given() const { return !matrix_file.empty() || !edges_file.empty(); }
};

struct UserGraph {
  Eigen::SparseMatrix<double, Eigen::RowMajor> W;
  std::string description;  ///< e.g. "W from W.json" or "edge list g.txt"
  std::string scheme;       ///< the weight scheme ("given" for a --matrix W)
  std::string digest;       ///< "path sha256:<64 hex>" of the file read
};

/// W for `num_agents` agents. Throws InvalidInput naming the file for a W that is not square and
/// finite (negative entries unless allow_negative), has rows not summing to 1 (the consensus step
/// of Algorithm 1 averages: |sum_j W_ij - 1| <= n 2^-52, the rounding of a row sum of n entries),
/// or whose size is not num_agents.
UserGraph load_user_graph(const GraphSource& source, int num_agents);

}  // namespace mdnpg::verify
