// The user's own models and graph (user_inputs.hpp).
#include "mdnpg/verify/user_inputs.hpp"

#include <cmath>
#include <filesystem>

#include "mdnpg/core/graph.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/tabular/text.hpp"
#include "mdnpg/verify/sha256.hpp"

namespace mdnpg::verify {
using json = nlohmann::json;
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::vector<ModelListEntry> read_models_list(const std::string& path) {
  const std::string text = tabular::read_text_file(path);
  json root;
  try {
    root = parse_json_limited(text, path);
  } catch (const json::exception& e) {
    throw InvalidInput(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!root.is_object() || !root.contains("models"))
    throw InvalidInput(path, "models", "", root.is_object() ? "missing" : brief_json(root),
                       "{\"models\": [path or {\"cassandra\": path, \"horizon\": H}, ...]}");
  const json& list = root["models"];
  if (!list.is_array() || list.empty())
    throw InvalidInput(path, "models", "", brief_json(list), "a non-empty array, one entry per agent");
  const auto dir = std::filesystem::path(path).parent_path();
  const auto resolve = [&](const std::string& p) {
    const std::filesystem::path fp(p);
    return (fp.is_absolute() ? fp : dir / fp).string();
  };
  std::vector<ModelListEntry> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& e = list[i];
    const std::string ix = format_index({static_cast<long long>(i)});
    if (e.is_string()) {
      out.push_back({resolve(e.get<std::string>()), 0});
      continue;
    }
    if (!e.is_object() || !e.contains("cassandra") || !e["cassandra"].is_string() || !e.contains("horizon") ||
        !e["horizon"].is_number_integer() || e.size() != 2)
      throw InvalidInput(path, "models", ix, brief_json(e),
                         "a path to a JSON model or {\"cassandra\": path, \"horizon\": H} (nothing else)");
    const auto H = e["horizon"].get<long long>();
    if (H < 1 || H > 100'000'000)
      throw InvalidInput(path, "models", ix + ".horizon", std::to_string(H), "integer horizon >= 1");
    out.push_back({resolve(e["cassandra"].get<std::string>()), static_cast<int>(H)});
  }
  return out;
}

bool ModelSources::given() const {
  return !mdp_files.empty() || !cassandra_files.empty() || !models_list.empty() || !collaborative.empty();
}

UserModels load_user_models(const ModelSources& src) {
  const int sources =
      !src.mdp_files.empty() + !src.cassandra_files.empty() + !src.models_list.empty() + !src.collaborative.empty();
  if (sources != 1)
    throw InvalidInput("options", "--mdp/--cassandra/--models/--collaborative", "", std::to_string(sources) + " given",
                       "exactly one model source (repeat --mdp or --cassandra for one model per agent)");
  if (src.horizon < 0) throw InvalidInput("options", "--horizon", "", std::to_string(src.horizon), "horizon >= 1");
  if (!src.cassandra_files.empty() && src.horizon == 0)
    throw InvalidInput("options", "--horizon", "", "missing",
                       "--horizon H >= 1 is required with --cassandra (the format has no horizon)");
  UserModels u;
  auto& mdps = u.models.mdps;
  if (!src.collaborative.empty()) {
    const auto cm = tabular::read_collaborative_json(src.collaborative);
    for (int i = 0; i < cm.num_agents(); ++i) {
      mdps.push_back(cm.agent(i));
      u.files.push_back(src.collaborative);
    }
    u.models.parametrization = cm.parametrization();
    u.description = "collaborative model " + src.collaborative + " (" + std::to_string(cm.num_agents()) +
                    " agents, product softmax policy)";
  } else {
    if (!src.models_list.empty())
      for (const auto& e : read_models_list(src.models_list)) {
        u.files.push_back(e.path);
        mdps.push_back(e.cassandra_horizon > 0 ? tabular::read_cassandra(e.path, e.cassandra_horizon)
                                               : tabular::read_mdp_json(e.path));
      }
    for (const auto& f : src.mdp_files) {
      u.files.push_back(f);
      mdps.push_back(tabular::read_mdp_json(f));
    }
    for (const auto& f : src.cassandra_files) {
      u.files.push_back(f);
      mdps.push_back(tabular::read_cassandra(f, src.horizon));
    }
    const int S = mdps[0].num_states(), A = mdps[0].num_actions();
    for (std::size_t i = 1; i < mdps.size(); ++i) {
      const char* field = mdps[i].num_states() != S ? "num_states" : "num_actions";
      const int v = mdps[i].num_states() != S ? mdps[i].num_states() : mdps[i].num_actions();
      if (mdps[i].num_states() != S || mdps[i].num_actions() != A)
        throw InvalidInput(u.files[i], field, "", std::to_string(v),
                           std::string("= ") + std::to_string(field[4] == 's' ? S : A) + ", the " + field + " of " +
                               u.files[0] + ": the agents share one tabular softmax parameter theta (d = S A)");
    }
    u.models.parametrization = tabular::SoftmaxParametrization::tabular(S, A);
    u.description =
        std::to_string(mdps.size()) + " model" + (mdps.size() == 1 ? "" : "s") + " (" + joined(u.files) + ")";
  }
  if (src.horizon > 0 && src.cassandra_files.empty())
    for (auto& m : mdps) m = m.with_horizon(src.horizon);
  std::vector<std::string> read = u.files;
  if (!src.models_list.empty()) read.insert(read.begin(), src.models_list);
  for (std::size_t i = 0; i < read.size(); ++i)
    if (i == 0 || read[i] != read[i - 1]) u.digests.push_back(read[i] + " sha256:" + sha256_file(read[i]));
  return u;
}

UserGraph load_user_graph(const GraphSource& src, int n) {
  if (src.given() == false || (!src.matrix_file.empty() && !src.edges_file.empty()))
    throw InvalidInput("options", "--matrix/--edges", "", src.given() ? "both" : "none", "exactly one graph source");
  UserGraph g;
  if (!src.edges_file.empty()) {
    const auto graph = graph::read_edge_list(src.edges_file, n);
    if (graph.num_vertices() != n)
      throw InvalidInput(src.edges_file, "agents", "", std::to_string(graph.num_vertices()),
                         "n = " + std::to_string(n) + ", the number of models");
    const auto scheme = graph::parse_weight_scheme(src.weights);
    g.W = graph::mixing_matrix(graph, scheme);
    g.scheme = graph::scheme_name(scheme);
    g.description = "edge list " + src.edges_file;
    g.digest = src.edges_file + " sha256:" + sha256_file(src.edges_file);
    return g;
  }
  auto f = graph::read_matrix_file(src.matrix_file);
  graph::require_valid(f.validation, src.matrix_file, src.allow_negative);
  if (f.W.rows() != n)
    throw InvalidInput(src.matrix_file, "W", "", std::to_string(f.W.rows()) + " x " + std::to_string(f.W.cols()),
                       "n x n with n = " + std::to_string(n) + ", the number of models (one agent per model)");
  // Rows summing to 1: the consensus step averages. The row sum of n entries in [0, 1] is exact up
  // to n roundings of at most 2^-53 each, hence the tolerance n 2^-52.
  const double tol = static_cast<double>(n) * std::ldexp(1.0, -52);
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (graph::SparseMatrix::InnerIterator it(f.W, i); it; ++it) sum += it.value();
    if (!(std::abs(sum - 1.0) <= tol))
      throw InvalidInput(
          src.matrix_file, "W", format_index({i}), "row sum " + format_general(sum, 17),
          "sum_j W_ij = 1 within n 2^-52 = " + format_general(tol, 3) + " (the consensus step averages)");
  }
  g.W = std::move(f.W);
  g.scheme = "given";
  g.description = "W from " + src.matrix_file;
  g.digest = src.matrix_file + " sha256:" + sha256_file(src.matrix_file);
  return g;
}

}  // namespace mdnpg::verify
