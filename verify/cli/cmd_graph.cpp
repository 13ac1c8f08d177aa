// mdnpg graph: communication graphs, mixing matrices W and the paper's
//   rho = || W - (1/n) 1 1^T ||_2   (eq. `def rho`, Assumption `assumption 6`)
// for a built-in topology with a weight scheme, a W file, a paper-code connectivity file or an
// edge list (pinned interface, README.md; definitions in lib/GRAPHS.md).
// Everything is computed before anything is written; bad input is exit 2 (InvalidInput).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>

#include "command.hpp"
#include "parse.hpp"
#include "mdnpg/core/graph.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"
#include "text_util.hpp"

namespace mdnpg::cli {
namespace {

using json = nlohmann::json;
using namespace mdnpg::graph;

/// Largest n whose W is printed as a matrix in the text form.
constexpr int kTextMatrixLimit = 12;

struct GraphOptions {
  std::string topology;           // --topology NAME
  std::string weights;            // --weights SCHEME (default metropolis; paper-* fix theirs)
  std::string matrix_file;        // --matrix W.json
  std::string connectivity_file;  // --connectivity FILE (paper-code layout)
  std::string edges_file;         // --edges FILE
  int agents = 0;
  int rows = 0, cols = 0, left = 0;
  double edge_probability = -1, radius = -1;
  std::uint64_t seed = 0;
  bool connected = false;
  int max_attempts = 100;
  std::string engine = "auto";
  double tol = 1e-10;
  int max_restarts = 0, krylov = 0;
  int contraction_steps = 50;
  bool allow_negative = false, allow_disconnected = false;
  bool json_out = false;
  std::string write;
};

/// W, the graph it lives on (if known), and where both came from.
struct Input {
  SparseMatrix W;
  std::optional<Graph> graph;
  std::string source_kind;    // topology | edges | matrix | connectivity
  std::string source;         // name for messages (file path or option)
  std::string topology_name;  // topology | ""
  std::string description;
  std::string scheme;  // weight scheme used to build W, "" for a W read from a file
  int attempts = 1;
  bool user_matrix = false;  // W came from the user (negative entries need --allow-negative)
  MatrixValidation validation;
};

std::string scheme_for(const GraphOptions& o, const std::optional<std::string>& fixed, const std::string& topology) {
  if (fixed) {
    if (!o.weights.empty() && parse_weight_scheme(o.weights) != parse_weight_scheme(*fixed))
      throw InvalidInput(
          "--weights", "weights", "", o.weights,
          "the weights of --topology " + topology + " (" + *fixed +
              "; it reproduces the released code) or none; use the plain topology name for other schemes");
    return *fixed;
  }
  return o.weights.empty() ? std::string("metropolis") : o.weights;
}

Input load_input(const GraphOptions& o) {
  const int sources =
      !o.topology.empty() + !o.matrix_file.empty() + !o.connectivity_file.empty() + !o.edges_file.empty();
  const bool matrix_with_graph =
      !o.matrix_file.empty() && (!o.topology.empty() || !o.edges_file.empty()) && sources == 2;
  if (sources == 0)
    throw InvalidInput("options", "source", "", "none",
                       "one of --topology NAME --agents n, --matrix W.json, --connectivity FILE, --edges FILE");
  if (sources > 1 && !matrix_with_graph)
    throw InvalidInput(
        "options", "source", "", std::to_string(sources) + " sources",
        "exactly one of --topology, --matrix, --connectivity, --edges (or --matrix with --topology/--edges, "
        "to check W's support against that graph)");
  Input in;
  // The graph, if the source has one.
  if (!o.topology.empty()) {
    TopologySpec spec;
    spec.name = o.topology;
    spec.num_agents = o.agents;
    spec.rows = o.rows;
    spec.cols = o.cols;
    spec.left = o.left;
    spec.edge_probability = o.edge_probability;
    spec.radius = o.radius;
    spec.seed = o.seed;
    spec.random.require_connected = o.connected;
    spec.random.max_attempts = o.max_attempts;
    Topology t = make_topology(spec);
    in.graph = std::move(t.graph);
    in.topology_name = t.name;
    in.description = t.description;
    in.attempts = t.attempts;
    in.source_kind = "topology";
    in.source = "--topology " + t.name;
    if (o.matrix_file.empty()) in.scheme = scheme_for(o, t.fixed_scheme, t.name);
  } else if (!o.edges_file.empty()) {
    in.graph = read_edge_list(o.edges_file, o.agents);
    in.description = "edge list " + o.edges_file;
    in.source_kind = "edges";
    in.source = o.edges_file;
    if (o.matrix_file.empty()) in.scheme = scheme_for(o, std::nullopt, "");
  }
  if (!o.matrix_file.empty() || !o.connectivity_file.empty()) {
    const std::string& path = o.matrix_file.empty() ? o.connectivity_file : o.matrix_file;
    MatrixFile f = read_matrix_file(path);
    if (!o.connectivity_file.empty() && f.format != "connectivity")
      throw InvalidInput(path, "keys", "", f.format + " layout",
                         "the paper-code layout {\"connectivity\": ..., \"pi\": ...} (use --matrix for {\"W\": ...})");
    const int n = static_cast<int>(f.W.rows());
    if (o.agents > 0 && o.agents != n)
      throw InvalidInput(path, "W", "", std::to_string(n) + " x " + std::to_string(n),
                         "n = --agents = " + std::to_string(o.agents));
    if (in.graph && in.graph->num_vertices() != n)
      throw InvalidInput(
          path, "W", "", std::to_string(n) + " x " + std::to_string(n),
          "as many agents as the graph of " + in.source + " (" + std::to_string(in.graph->num_vertices()) + ")");
    if (!o.weights.empty() && o.connectivity_file.empty())
      throw InvalidInput("--weights", "weights", "", o.weights, "no --weights with --matrix (W is given)");
    in.source = path;
    if (!in.graph && f.graph) in.graph = std::move(f.graph);
    in.source_kind = o.matrix_file.empty() ? "connectivity" : "matrix";
    if (in.description.empty()) in.description = (f.graph_type.empty() ? f.format : f.graph_type) + " W from " + path;
    if (!o.connectivity_file.empty() && !o.weights.empty()) {
      in.scheme = o.weights;  // rebuild W on the file's graph
      in.description = "graph of " + path + " (" + f.graph_type + ")";
    } else {
      in.W = std::move(f.W);
      in.validation = f.validation;
      in.user_matrix = true;
    }
  }
  if (!in.scheme.empty()) in.W = mixing_matrix(*in.graph, parse_weight_scheme(in.scheme));
  if (in.user_matrix) require_valid(in.validation, in.source, o.allow_negative);
  return in;
}

std::string yes(bool b) { return b ? "yes" : "no"; }

std::string fixed(double x, int digits = 17) { return format_general(x, digits); }

std::string estimate_line(const Estimate& e) {
  std::string s = fixed(e.value) + "  [" + status_name(e.status) + "; " + e.method;
  if (e.status == SolveStatus::Converged || e.status == SolveStatus::NotConverged)
    s += "; " + std::to_string(e.restarts) + " restarts, " + std::to_string(e.matvecs) + " products, residual " +
         fixed(e.residual, 3);
  if (e.error_bound) {
    const bool krylov = e.status == SolveStatus::Converged || e.status == SolveStatus::NotConverged ||
                        (e.status == SolveStatus::Identity && e.residual > 0);
    s += krylov ? "; |error| <= " + fixed(*e.error_bound, 3) + " if the Ritz value is the extreme one"
                : "; |error| <= " + fixed(*e.error_bound, 3);
  }
  return s + "]";
}

std::string text_report(const Input& in, const GraphOptions& o, const Analysis& a, const std::string& config) {
  const StructureReport& s = a.structure;
  const SpectralReport& p = a.spectral;
  std::ostringstream t;
  t << "mdnpg graph: " << config << "\n";
  t << "W: " << s.n << " x " << s.n << ", " << s.nnz << " stored entries";
  if (in.graph)
    t << "; graph: " << in.graph->num_edges() << " edges, degrees " << in.graph->min_degree() << ".."
      << in.graph->max_degree();
  if (in.attempts > 1) t << "; " << in.attempts << " samples to get a connected graph";
  t << "\n";
  if (s.n <= kTextMatrixLimit) {
    const Eigen::MatrixXd D = to_dense(in.W);
    for (int i = 0; i < s.n; ++i) {
      t << "  ";
      for (int j = 0; j < s.n; ++j) t << std::setw(10) << fixed(D(i, j), 6) << (j + 1 < s.n ? " " : "\n");
    }
  }
  t << "checks\n";
  t << "  nonnegative          " << yes(s.nonnegative) << "  (min entry " << fixed(s.min_entry, 6) << ")\n";
  t << "  row stochastic       " << yes(s.row_stochastic) << "  (max |row sum - 1| = " << fixed(s.max_row_sum_error, 3)
    << ")\n";
  t << "  column stochastic    " << yes(s.column_stochastic)
    << "  (max |column sum - 1| = " << fixed(s.max_column_sum_error, 3) << ")\n";
  t << "  doubly stochastic    " << yes(s.doubly_stochastic) << "  (Assumption `assumption 6`)\n";
  t << "  symmetric            " << yes(s.symmetric) << "  (max |W_ij - W_ji| = " << fixed(s.max_asymmetry, 3) << ")\n";
  t << "  support in graph     "
    << (s.support_in_graph
            ? yes(*s.support_in_graph) + "  (" + std::to_string(s.entries_outside_graph) + " entries outside)"
            : std::string("n/a (no separate graph)"))
    << "\n";
  t << "  connected            " << yes(s.connected) << "  (" << s.num_components << " component"
    << (s.num_components == 1 ? "" : "s") << ")\n";
  t << "  strongly connected   " << yes(s.strongly_connected) << "\n";
  t << "  primitive            " << yes(s.primitive) << "  (period " << s.period << ")\n";
  t << "  W^T W irreducible    " << yes(s.gram_irreducible) << "  (" << s.gram_components << " class"
    << (s.gram_components == 1 ? "" : "es") << ")\n";
  t << "spectrum (" << engine_name(p.engine) << " engine)\n";
  t << "  rho = ||W - J/n||_2          " << estimate_line(p.rho) << "\n";
  t << "  certified bracket            [" << fixed(p.rho_lower) << ", " << fixed(p.rho_upper) << "]\n";
  t << "  1 - rho^2                    " << fixed(p.one_minus_rho_squared) << "  (over the bracket: ["
    << fixed(p.one_minus_rho_squared_lower, 6) << ", " << fixed(p.one_minus_rho_squared_upper, 6) << "])\n";
  if (p.spectral_radius) t << "  spectral radius of W - J/n   " << estimate_line(*p.spectral_radius) << "\n";
  if (p.slem) t << "  SLEM of W                    " << estimate_line(*p.slem) << "\n";
  t << "  rho < 1                      " << (a.rho_below_one ? yes(*a.rho_below_one) : std::string("undecided"));
  if (a.rho_below_one_basis == "structural")
    t << "  (structural: W >= 0 doubly stochastic, so rho < 1 iff W^T W is irreducible)";
  else if (a.rho_below_one_basis == "numerical")
    t << "  (numerical: the certified bracket)";
  t << "\n";
  if (!a.rho_explanation.empty()) t << "  why                          " << a.rho_explanation << "\n";
  t << "consensus contraction (" << a.contraction.steps << " steps of x <- W x from a seeded uniform start)\n";
  t << "  worst one-step ratio         " << fixed(a.contraction.worst_ratio)
    << "  (<= rho: " << yes(a.contraction.within_rho) << ")\n";
  t << "  geometric mean ratio         " << fixed(a.contraction.geometric_mean_ratio) << "\n";
  if (s.n > kDenseLimit && !o.write.empty()) t << "W written in the sparse layout (n > " << kDenseLimit << ")\n";
  return t.str();
}

}  // namespace

Command make_graph_command() {
  Command c;
  c.name = "graph";
  c.summary = "communication graphs, mixing matrices W and the spectral gap rho = ||W - J/n||_2";
  c.run = [](const std::vector<std::string>& args, std::ostream& out, std::ostream&) -> int {
    GraphOptions o;
    CLI::App app{
        "mdnpg graph: a mixing matrix W and the paper's rho = ||W - 11^T/n||_2 (eq. def rho), with its checks.\n"
        "Sources: --topology NAME --agents n [--weights SCHEME] | --matrix W.json | --connectivity FILE | --edges "
        "FILE."};
    std::string topo_help = "built-in topology: ";
    for (const auto& n : topology_names()) topo_help += n + " ";
    app.add_option("--topology", o.topology, topo_help);
    app.add_option("--agents,-n", o.agents, "number of agents n");
    app.add_option("--weights", o.weights,
                   "weight scheme: metropolis (default), lazy-metropolis, max-degree, uniform (1/(deg+1) on the closed "
                   "neighbourhood), best-constant, paper (= max-degree, the released code's rule)");
    app.add_option("--matrix", o.matrix_file,
                   "W file: {\"W\": [[...]]}, {\"num_agents\": n, \"W_sparse\": [[i,j,w],...]} or the paper-code "
                   "{\"connectivity\", \"pi\"}; with --topology/--edges, W's support is checked against that graph");
    app.add_option(
        "--connectivity", o.connectivity_file,
        "paper-code connectivity JSON: W = its \"pi\" on its graph (with --weights: W rebuilt on that graph)");
    app.add_option("--edges", o.edges_file, "edge list file: \"i j\" per line, 0-based, '#' comments");
    app.add_option("--rows", o.rows, "grid/torus rows");
    app.add_option("--cols", o.cols, "grid/torus columns");
    app.add_option("--left", o.left, "bipartite: size of the first part (default ceil(n/2))");
    app.add_option("-p,--edge-probability", o.edge_probability, "erdos-renyi edge probability (default 2 ln n / n)");
    app.add_option("--radius", o.radius, "random-geometric radius (default sqrt(2 ln n / (pi n)))");
    add_seed_option(app, o.seed, "root seed: random graphs, Lanczos start vector, contraction start (default 0)");
    app.add_flag("--connected", o.connected, "random graphs: resample until connected");
    app.add_option("--max-attempts", o.max_attempts, "random graphs: samples allowed with --connected (default 100)");
    app.add_option("--engine", o.engine,
                   "dense (exact, Eigen), sparse (matrix-free Lanczos, Spectra), circulant (the closed-form "
                   "spectrum of a circulant W: rings, tori) or auto (dense iff n <= 2000, else circulant when W "
                   "is circulant, else sparse; default)");
    app.add_option("--tol", o.tol, "sparse engine: relative residual tolerance (default 1e-10)");
    app.add_option("--max-restarts", o.max_restarts,
                   "sparse engine: restart limit (default 0 = automatic work budget)");
    app.add_option("--krylov", o.krylov, "sparse engine: Krylov dimension ncv (default 0 = automatic)");
    app.add_option("--contraction-steps", o.contraction_steps, "steps of x <- W x measured (default 50)");
    app.add_flag("--allow-negative", o.allow_negative,
                 "analyse a W file with negative entries instead of rejecting it");
    app.add_flag("--allow-disconnected", o.allow_disconnected,
                 "analyse a disconnected graph/W instead of rejecting it");
    app.add_flag("--json", o.json_out, "print one JSON object (the pinned keys, README.md) instead of text");
    app.add_option("--write", o.write, "also write W to this file ({\"W\"} for n <= 2000, else the sparse layout)");
    if (!parse_or_help(app, args, out)) return kExitOk;

    // Validate and compute everything before writing anything.
    AnalysisOptions ao;
    ao.spectral.engine = parse_engine(o.engine);
    ao.spectral.tolerance = o.tol;
    ao.spectral.max_restarts = o.max_restarts;
    ao.spectral.krylov_dimension = o.krylov;
    ao.spectral.seed = derive_seed(o.seed, 1);
    ao.seed = derive_seed(o.seed, 2);
    ao.contraction_steps = o.contraction_steps;
    if (o.agents < 0) throw InvalidInput("--agents", "agents", "", std::to_string(o.agents), "n >= 1");
    const Input in = load_input(o);
    const Graph* g = in.graph ? &*in.graph : nullptr;
    if (g && !is_connected(*g) && !o.allow_disconnected) {
      int k = 0;
      connected_components(*g, &k);
      throw InvalidInput(in.source, "graph", "", std::to_string(k) + " components",
                         "a connected communication graph (pass --allow-disconnected to analyse it anyway)");
    }
    const StructureReport pre = check_structure(in.W, g);
    if (!pre.connected && !o.allow_disconnected)
      throw InvalidInput(in.source, "W", "", "support graph with " + std::to_string(pre.num_components) + " components",
                         "a connected communication graph (pass --allow-disconnected to analyse it anyway)");
    const Analysis a = analyze(in.W, g, ao);
    const int n = a.structure.n;

    json config;
    config["source"] = in.source_kind;
    config["input"] = in.source;
    config["description"] = in.description;
    config["n"] = n;
    config["weights"] = in.scheme.empty() ? json() : json(scheme_name(parse_weight_scheme(in.scheme)));
    config["weights_requested"] = in.scheme.empty() ? json() : json(in.scheme);
    config["seed"] = o.seed;
    config["engine_requested"] = o.engine;
    std::string config_line = in.description + ", n = " + std::to_string(n) +
                              (in.scheme.empty() ? std::string(", W from file") : ", weights " + in.scheme) +
                              ", seed " + std::to_string(o.seed) + ", engine " + o.engine;

    std::string output;
    if (o.json_out) {
      json j = analysis_to_json(a);
      j["config"] = config;
      j["topology"] = in.topology_name.empty() ? json() : json(in.topology_name);
      if (g) {
        json gj;
        gj["num_edges"] = g->num_edges();
        gj["min_degree"] = g->min_degree();
        gj["max_degree"] = g->max_degree();
        gj["connected"] = is_connected(*g);
        gj["attempts"] = in.attempts;
        j["graph"] = gj;
      }
      if (n <= kDenseLimit) {
        j["W"] = matrix_to_json(in.W, kDenseLimit)["W"];
      } else {
        j["W_omitted"] = "n = " + std::to_string(n) + " > " + std::to_string(kDenseLimit) +
                         ": the dense n x n W is not printed (--write FILE stores it in the sparse layout)";
      }
      output = j.dump() + "\n";
    } else {
      output = text_report(in, o, a, printable(config_line));
    }
    if (!o.write.empty()) write_file_atomically(o.write, matrix_to_json(in.W, kDenseLimit).dump() + "\n");
    out << output;
    return kExitOk;
  };
  return c;
}

}  // namespace mdnpg::cli
