// Files of the graph module: W as JSON (the pinned {"W": [[...]]}, a sparse layout for large n,
// and the paper's released-code connectivity files {"connectivity": A + I, "pi": W}), edge lists,
// and the JSON form of an analysis (the keys of `mdnpg graph --json`, pinned in README.md).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mdnpg/core/graph/analysis.hpp"
#include "mdnpg/core/graph/matrix.hpp"
#include "mdnpg/core/graph/topology.hpp"

namespace mdnpg::graph {

/// A W read from a file, with the graph it came with (connectivity files only).
struct MatrixFile {
  std::string format;  ///< "dense" ({"W"}), "sparse" ({"num_agents", "W_sparse"}), "connectivity"
  SparseMatrix W;
  MatrixValidation validation;  ///< of the entries as read (square and finite hold, or it threw)
  std::optional<Graph> graph;   ///< connectivity files: the "connectivity" matrix minus its diagonal
  std::string graph_type;       ///< connectivity files: their "graph_type" ("FC", "Ring", "Bipar")
};

/// Reads {"W": [[...], ...]}, {"num_agents": n, "W_sparse": [[i, j, w], ...]} (repeated (i, j)
/// rejected) or {"connectivity": [[0/1]], "pi": [[...]]} (connectivity symmetric 0/1 with a
/// diagonal that is ignored; "num_agents", if present, must match). Throws InvalidInput naming
/// the file, field, index, value and constraint for a syntax error, a non-square or ragged W, a
/// non-number or non-finite entry (JSON has no NaN/Infinity; 1e999 overflows), or bad shapes.
/// Negative entries are read (validation.nonnegative says so); the caller decides.
MatrixFile read_matrix_file(const std::string& path);
/// The same from the file's text (path names it in messages).
MatrixFile parse_matrix_text(const std::string& text, const std::string& path);
/// The same from an already parsed document (source names the origin in messages).
MatrixFile parse_matrix_json(const nlohmann::json& doc, const std::string& source);

/// Edge list: one "i j" pair per line (0-based; blank lines and text after '#' ignored).
/// n = num_agents if > 0 (ends must be < n), else 1 + the largest end.
Graph read_edge_list(const std::string& path, int num_agents = 0);
/// The same from the file's text (source names it in messages).
Graph parse_edge_list(const std::string& text, const std::string& source, int num_agents = 0);

/// {"W": dense} for n <= dense_limit, else {"num_agents": n, "W_sparse": [[i, j, w], ...]}
/// (both readable by read_matrix_file). Doubles are written to round-trip.
nlohmann::json matrix_to_json(const SparseMatrix& W, int dense_limit = kDenseLimit);

/// The analysis as `mdnpg graph --json` prints it (without the W and configuration keys).
nlohmann::json analysis_to_json(const Analysis& a);
nlohmann::json estimate_to_json(const Estimate& e);

}  // namespace mdnpg::graph
