// Files and JSON of the graph module (io.hpp).
#include "mdnpg/core/graph/io.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/json_input.hpp"
#include "mdnpg/tabular/model_io.hpp"

namespace mdnpg::graph {
namespace {

using json = nlohmann::json;

std::string shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

/// A square n x n numeric matrix from nested arrays (field names the key in messages).
Eigen::MatrixXd dense_from_json(const json& a, const std::string& source, const std::string& field) {
  if (!a.is_array() || a.empty())
    throw InvalidInput(source, field, "", shown(a), "a non-empty array of rows (an n x n nested array)");
  const auto n = static_cast<Eigen::Index>(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!a[i].is_array())
      throw InvalidInput(source, field, format_index({static_cast<long long>(i)}), shown(a[i]),
                         "an array (a row of W)");
  const std::size_t m0 = a[0].size();
  bool same = true;
  for (const auto& row : a) same = same && row.size() == m0;
  if (same && static_cast<Eigen::Index>(m0) != n)
    throw InvalidInput(source, field, "", std::to_string(n) + " x " + std::to_string(m0) + " (rows x columns)",
                       "a square n x n matrix");
  Eigen::MatrixXd W(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const json& row = a[static_cast<std::size_t>(i)];
    if (static_cast<Eigen::Index>(row.size()) != n)
      throw InvalidInput(source, field + format_index({i}), ".length", std::to_string(row.size()),
                         "n = " + std::to_string(n) + " entries (W is square: as many columns as rows)");
    for (Eigen::Index j = 0; j < n; ++j) {
      const json& v = row[static_cast<std::size_t>(j)];
      if (!v.is_number())
        throw InvalidInput(source, field, format_index({i, j}), shown(v),
                           "a finite number (JSON has no NaN or Infinity)");
      W(i, j) = v.get<double>();
    }
  }
  return W;
}

/// The JSON of a W file, syntax errors as InvalidInput.
json parse_text(const std::string& text, const std::string& path) {
  try {
    return parse_json_limited(text, path);
  } catch (const json::out_of_range& e) {
    // nlohmann reports an overflowing number (1e999) here.
    throw InvalidInput(path, "number", "", e.what(), "a finite number (a weight must be finite)");
  } catch (const json::parse_error& e) {
    throw InvalidInput(path, std::string("JSON syntax error: ") + e.what() +
                                 ": violated constraint: valid JSON (NaN and Infinity are not JSON numbers; a weight "
                                 "must be finite)");
  }
}

}  // namespace

MatrixFile parse_matrix_json(const json& doc, const std::string& source) {
  if (!doc.is_object())
    throw InvalidInput(source, "document", "", shown(doc),
                       "a JSON object with \"W\", \"W_sparse\" or \"connectivity\" and \"pi\"");
  const int layouts = doc.contains("W") + doc.contains("W_sparse") + doc.contains("connectivity");
  if (layouts != 1)
    throw InvalidInput(
        source, "keys", "", std::to_string(layouts) + " layouts",
        "exactly one of \"W\" (dense), \"W_sparse\" (with \"num_agents\"), \"connectivity\" (with \"pi\")");
  MatrixFile f;
  if (doc.contains("W")) {
    f.format = "dense";
    const Eigen::MatrixXd W = dense_from_json(doc["W"], source, "W");
    f.validation = validate_matrix(W);
    require_valid(f.validation, source, true);
    f.W = to_sparse(W);
    if (doc.contains("num_agents") && doc["num_agents"] != json(W.rows()))
      throw InvalidInput(source, "num_agents", "", shown(doc["num_agents"]),
                         "the size of W, " + std::to_string(W.rows()));
    return f;
  }
  if (doc.contains("W_sparse")) {
    f.format = "sparse";
    const json& nj = doc.contains("num_agents") ? doc["num_agents"] : json();
    if (!nj.is_number_integer() || nj.get<long long>() < 1 || nj.get<long long>() > (1LL << 30))
      throw InvalidInput(source, "num_agents", "", shown(nj), "an integer 1 <= n <= 2^30 (required with \"W_sparse\")");
    const int n = nj.get<int>();
    const json& e = doc["W_sparse"];
    if (!e.is_array()) throw InvalidInput(source, "W_sparse", "", shown(e), "an array of [i, j, w] triples");
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) {
      const json& x = e[k];
      const std::string idx = format_index({static_cast<long long>(k)});
      if (!x.is_array() || x.size() != 3 || !x[0].is_number_integer() || !x[1].is_number_integer())
        throw InvalidInput(source, "W_sparse", idx, shown(x), "a triple [i, j, w] with integer i, j");
      const long long i = x[0].get<long long>(), j = x[1].get<long long>();
      if (i < 0 || j < 0 || i >= n || j >= n)
        throw InvalidInput(source, "W_sparse", idx, shown(x), "0 <= i, j < num_agents = " + std::to_string(n));
      if (!x[2].is_number())
        throw InvalidInput(source, "W_sparse", idx + "[2]", shown(x[2]),
                           "a finite number (JSON has no NaN or Infinity)");
      const double w = x[2].get<double>();
      if (!std::isfinite(w)) throw InvalidInput(source, "W_sparse", idx + "[2]", format_value(w), "a finite number");
      if (w < 0 && f.validation.nonnegative) {
        f.validation.nonnegative = false;
        f.validation.first_negative =
            MatrixValidation::Violation{"W", format_index({i, j}), format_value(w), "W_ij >= 0"};
      }
      if (w != 0.0) t.emplace_back(static_cast<int>(i), static_cast<int>(j), w);
    }
    f.W = SparseMatrix(n, n);
    bool duplicate = false;
    f.W.setFromTriplets(t.begin(), t.end(), [&](double a, double b) {
      duplicate = true;
      return a + b;
    });
    if (duplicate) {
      // Find the repeated pair for the message.
      std::set<std::pair<int, int>> seen;
      for (const auto& x : t)
        if (!seen.insert({x.row(), x.col()}).second)
          throw InvalidInput(source, "W_sparse", "",
                             "[" + std::to_string(x.row()) + ", " + std::to_string(x.col()) + ", ...]",
                             "each (i, j) at most once");
    }
    return f;
  }
  f.format = "connectivity";
  if (!doc.contains("pi"))
    throw InvalidInput(source, "pi", "", "missing", "a \"pi\" matrix (W) next to \"connectivity\"");
  const Eigen::MatrixXd A = dense_from_json(doc["connectivity"], source, "connectivity");
  const Eigen::MatrixXd W = dense_from_json(doc["pi"], source, "pi");
  if (A.rows() != W.rows())
    throw InvalidInput(source, "pi", "", std::to_string(W.rows()) + " x " + std::to_string(W.rows()),
                       "the size of \"connectivity\", " + std::to_string(A.rows()));
  const Eigen::Index n = A.rows();
  if (doc.contains("num_agents") && doc["num_agents"] != json(n))
    throw InvalidInput(source, "num_agents", "", shown(doc["num_agents"]),
                       "the size of the matrices, " + std::to_string(n));
  std::vector<std::pair<int, int>> edges;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double a = A(i, j);
      if (a != 0.0 && a != 1.0)
        throw InvalidInput(source, "connectivity", format_index({i, j}), format_value(a),
                           "0 or 1 (an adjacency matrix)");
      if (a != A(j, i))
        throw InvalidInput(source, "connectivity", format_index({i, j}), format_value(a),
                           "= connectivity" + format_index({j, i}) + " (the paper's graphs are undirected)");
      if (a == 1.0 && i < j) edges.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  f.graph = Graph::from_edges(static_cast<int>(n), edges, source);
  f.validation = validate_matrix(W);
  require_valid(f.validation, source, true);
  f.W = to_sparse(W);
  if (doc.contains("graph_type") && doc["graph_type"].is_string()) f.graph_type = doc["graph_type"].get<std::string>();
  return f;
}

MatrixFile read_matrix_file(const std::string& path) { return parse_matrix_text(tabular::read_text_file(path), path); }

MatrixFile parse_matrix_text(const std::string& text, const std::string& path) {
  const json doc = parse_text(text, path);
  try {
    return parse_matrix_json(doc, path);
  } catch (const InvalidInput& e) {
    throw e.with_source(path);
  }
}

Graph read_edge_list(const std::string& path, int num_agents) {
  return parse_edge_list(tabular::read_text_file(path), path, num_agents);
}

Graph parse_edge_list(const std::string& text, const std::string& path, int num_agents) {
  std::istringstream f(text);
  std::vector<std::pair<int, int>> edges;
  std::string line;
  long long lineno = 0;
  int max_end = -1;
  while (std::getline(f, line)) {
    ++lineno;
    const auto hash = line.find('#');
    const std::string body = line.substr(0, hash);
    std::istringstream is(body);
    long long i = 0, j = 0;
    std::string rest;
    if (!(is >> std::ws) || is.eof()) continue;  // blank or comment-only line
    if (!(is >> i >> j) || (is >> rest) || i < 0 || j < 0 || i >= (1LL << 30) || j >= (1LL << 30))
      throw InvalidInput(path, "line", format_index({lineno}), "\"" + printable(body.substr(0, 80)) + "\"",
                         "two integers \"i j\" with 0 <= i, j < 2^30 (0-based agents; '#' starts a comment)");
    if (num_agents > 0 && (i >= num_agents || j >= num_agents))
      throw InvalidInput(path, "line", format_index({lineno}), "\"" + printable(body.substr(0, 80)) + "\"",
                         "0 <= i, j < n = " + std::to_string(num_agents) + " (--agents)");
    edges.emplace_back(static_cast<int>(i), static_cast<int>(j));
    max_end = std::max<int>(max_end, static_cast<int>(std::max(i, j)));
  }
  const int n = num_agents > 0 ? num_agents : max_end + 1;
  if (n < 1) throw InvalidInput(path, "edges", "", "none", "at least one edge, or --agents n");
  return Graph::from_edges(n, edges, path);
}

json matrix_to_json(const SparseMatrix& W, int dense_limit) {
  const Eigen::Index n = W.rows();
  json out = json::object();
  if (n <= dense_limit) {
    json rows = json::array();
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<double> row(static_cast<std::size_t>(n), 0.0);
      for (SparseMatrix::InnerIterator it(W, i); it; ++it) row[static_cast<std::size_t>(it.col())] = it.value();
      rows.push_back(row);
    }
    out["W"] = std::move(rows);
  } else {
    out["num_agents"] = n;
    json e = json::array();
    for (Eigen::Index i = 0; i < n; ++i)
      for (SparseMatrix::InnerIterator it(W, i); it; ++it) e.push_back(json::array({i, it.col(), it.value()}));
    out["W_sparse"] = std::move(e);
  }
  return out;
}

json estimate_to_json(const Estimate& e) {
  json j;
  j["value"] = e.value;
  j["status"] = status_name(e.status);
  j["method"] = e.method;
  j["restarts"] = e.restarts;
  j["matvecs"] = e.matvecs;
  j["residual"] = e.residual;
  j["error_bound"] = e.error_bound ? json(*e.error_bound) : json();
  return j;
}

json analysis_to_json(const Analysis& a) {
  const StructureReport& s = a.structure;
  const SpectralReport& p = a.spectral;
  json j;
  j["n"] = s.n;
  j["nnz"] = s.nnz;
  j["nonnegative"] = s.nonnegative;
  j["min_entry"] = s.min_entry;
  j["row_stochastic"] = s.row_stochastic;
  j["column_stochastic"] = s.column_stochastic;
  j["doubly_stochastic"] = s.doubly_stochastic;
  j["max_row_sum_error"] = s.max_row_sum_error;
  j["max_column_sum_error"] = s.max_column_sum_error;
  j["symmetric"] = s.symmetric;
  j["max_asymmetry"] = s.max_asymmetry;
  j["support_in_graph"] = s.support_in_graph ? json(*s.support_in_graph) : json();
  if (s.support_in_graph) j["entries_outside_graph"] = s.entries_outside_graph;
  j["connected"] = s.connected;
  j["num_components"] = s.num_components;
  j["strongly_connected"] = s.strongly_connected;
  j["period"] = s.period;
  j["primitive"] = s.primitive;
  j["gram_irreducible"] = s.gram_irreducible;
  j["gram_components"] = s.gram_components;
  j["positive_diagonal"] = s.positive_diagonal;
  j["engine"] = engine_name(p.engine);
  j["rho"] = p.rho.value;
  j["rho_lower"] = p.rho_lower;
  j["rho_upper"] = p.rho_upper;
  j["one_minus_rho_squared"] = p.one_minus_rho_squared;
  j["one_minus_rho_squared_bracket"] = json::array({p.one_minus_rho_squared_lower, p.one_minus_rho_squared_upper});
  j["spectral_radius"] = p.spectral_radius ? json(p.spectral_radius->value) : json();
  j["slem"] = p.slem ? json(p.slem->value) : json();
  j["rho_below_one"] = a.rho_below_one ? json(*a.rho_below_one) : json();
  j["rho_below_one_basis"] = a.rho_below_one_basis.empty() ? json() : json(a.rho_below_one_basis);
  j["rho_explanation"] = a.rho_explanation.empty() ? json() : json(a.rho_explanation);
  json solver;
  solver["rho"] = estimate_to_json(p.rho);
  if (p.spectral_radius) solver["spectral_radius"] = estimate_to_json(*p.spectral_radius);
  if (p.slem) solver["slem"] = estimate_to_json(*p.slem);
  j["solver"] = std::move(solver);
  if (!p.eigenvalues.empty()) {
    json ev = json::array();
    for (const auto& z : p.eigenvalues) ev.push_back(json::array({z.real(), z.imag()}));
    j["eigenvalues"] = std::move(ev);
  }
  if (!p.singular_values.empty()) j["singular_values"] = p.singular_values;
  json c;
  c["steps"] = a.contraction.steps;
  c["worst_ratio"] = a.contraction.worst_ratio;
  c["geometric_mean_ratio"] = a.contraction.geometric_mean_ratio;
  c["tolerance"] = a.contraction.tolerance;
  c["within_rho"] = a.contraction.within_rho;
  j["contraction"] = std::move(c);
  return j;
}

}  // namespace mdnpg::graph
