// Graphs and topologies (topology.hpp).
#include "mdnpg/core/graph/topology.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::graph {
namespace {

std::string str(long long x) { return std::to_string(x); }

void require(bool ok, const std::string& source, const std::string& field, long long value,
             const std::string& constraint) {
  if (!ok) throw InvalidInput(source, field, "", str(value), constraint);
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

Graph Graph::from_edges(int n, std::span<const std::pair<int, int>> edges, const std::string& source) {
  require(n >= 0, source, "n", n, "n >= 0");
  // The counts, the insertion positions and the CSR offsets (8 bytes each per agent) and 2 |E|
  // neighbour entries (4 bytes each): a 10-byte edge list naming agent 2^30 - 1 would otherwise
  // ask for 24 GiB.
  require_memory(source, 24.0 * (n + 1.0) + 8.0 * static_cast<double>(edges.size()),
                 "24 bytes per agent and 8 per edge, n = " + std::to_string(n));
  Graph g;
  g.n_ = n;
  const auto un = static_cast<std::size_t>(n);
  std::vector<std::int64_t> count(un + 1, 0);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto [i, j] = edges[k];
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw InvalidInput(source, "edge", format_index({static_cast<long long>(k)}), "(" + str(i) + ", " + str(j) + ")",
                         "0 <= i, j < n = " + str(n));
    if (i == j) continue;
    ++count[static_cast<std::size_t>(i) + 1];
    ++count[static_cast<std::size_t>(j) + 1];
  }
  std::partial_sum(count.begin(), count.end(), count.begin());
  std::vector<int> adj(static_cast<std::size_t>(count[un]));
  std::vector<std::int64_t> pos(count.begin(), count.end() - 1);
  for (const auto& [i, j] : edges) {
    if (i == j) continue;
    adj[static_cast<std::size_t>(pos[static_cast<std::size_t>(i)]++)] = j;
    adj[static_cast<std::size_t>(pos[static_cast<std::size_t>(j)]++)] = i;
  }
  // Sort and deduplicate every neighbour list, compacting in place.
  g.offset_.assign(un + 1, 0);
  std::int64_t out = 0;
  for (std::size_t v = 0; v < un; ++v) {
    auto b = adj.begin() + count[v], e = adj.begin() + count[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    for (auto it = b; it != e; ++it) adj[static_cast<std::size_t>(out++)] = *it;
    g.offset_[v + 1] = out;
  }
  adj.resize(static_cast<std::size_t>(out));
  adj.shrink_to_fit();
  g.adjacency_ = std::move(adj);
  return g;
}

bool Graph::has_edge(int u, int v) const {
  if (u < 0 || v < 0 || u >= n_ || v >= n_) return false;
  const auto nb = neighbours(u);
  return std::binary_search(nb.begin(), nb.end(), v);
}

int Graph::max_degree() const {
  int d = 0;
  for (int v = 0; v < n_; ++v) d = std::max(d, degree(v));
  return d;
}

int Graph::min_degree() const {
  if (n_ == 0) return 0;
  int d = degree(0);
  for (int v = 1; v < n_; ++v) d = std::min(d, degree(v));
  return d;
}

std::vector<std::pair<int, int>> Graph::edges() const {
  std::vector<std::pair<int, int>> e;
  e.reserve(static_cast<std::size_t>(num_edges()));
  for (int i = 0; i < n_; ++i)
    for (int j : neighbours(i))
      if (i < j) e.emplace_back(i, j);
  return e;
}

std::vector<int> connected_components(const Graph& g, int* num_components) {
  const int n = g.num_vertices();
  std::vector<int> comp(static_cast<std::size_t>(n), -1);
  std::vector<int> stack;
  int c = 0;
  for (int s = 0; s < n; ++s) {
    if (comp[static_cast<std::size_t>(s)] >= 0) continue;
    comp[static_cast<std::size_t>(s)] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : g.neighbours(v))
        if (comp[static_cast<std::size_t>(w)] < 0) {
          comp[static_cast<std::size_t>(w)] = c;
          stack.push_back(w);
        }
    }
    ++c;
  }
  if (num_components) *num_components = c;
  return comp;
}

bool is_connected(const Graph& g) {
  int c = 0;
  connected_components(g, &c);
  return c <= 1;
}

Graph ring_graph(int n) {
  require(n >= 3, "topology ring", "n", n, "n >= 3 (a ring needs three agents; use path for n <= 2)");
  std::vector<std::pair<int, int>> e;
  e.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
  return Graph::from_edges(n, e);
}

Graph complete_graph(int n) {
  require(n >= 1, "topology complete", "n", n, "n >= 1");
  require(n <= 20000, "topology complete", "n", n, "n <= 20000 (n(n-1)/2 edges)");
  std::vector<std::pair<int, int>> e;
  e.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n - 1) / 2);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
  return Graph::from_edges(n, e);
}

Graph star_graph(int n) {
  require(n >= 1, "topology star", "n", n, "n >= 1");
  std::vector<std::pair<int, int>> e;
  for (int i = 1; i < n; ++i) e.emplace_back(0, i);
  return Graph::from_edges(n, e);
}

Graph path_graph(int n) {
  require(n >= 1, "topology path", "n", n, "n >= 1");
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return Graph::from_edges(n, e);
}

Graph grid_graph(int rows, int cols) {
  require(rows >= 1, "topology grid", "rows", rows, "rows >= 1");
  require(cols >= 1, "topology grid", "cols", cols, "cols >= 1");
  require(static_cast<long long>(rows) * cols <= (1LL << 30), "topology grid", "rows*cols",
          static_cast<long long>(rows) * cols, "rows * cols <= 2^30");
  std::vector<std::pair<int, int>> e;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int v = r * cols + c;
      if (c + 1 < cols) e.emplace_back(v, v + 1);
      if (r + 1 < rows) e.emplace_back(v, v + cols);
    }
  return Graph::from_edges(rows * cols, e);
}

Graph torus_graph(int rows, int cols) {
  require(rows >= 3, "topology torus", "rows", rows, "rows >= 3 (shorter cycles would repeat edges)");
  require(cols >= 3, "topology torus", "cols", cols, "cols >= 3 (shorter cycles would repeat edges)");
  require(static_cast<long long>(rows) * cols <= (1LL << 30), "topology torus", "rows*cols",
          static_cast<long long>(rows) * cols, "rows * cols <= 2^30");
  std::vector<std::pair<int, int>> e;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int v = r * cols + c;
      e.emplace_back(v, r * cols + (c + 1) % cols);
      e.emplace_back(v, ((r + 1) % rows) * cols + c);
    }
  return Graph::from_edges(rows * cols, e);
}

Graph hypercube_graph(int dimension) {
  require(dimension >= 0 && dimension <= 24, "topology hypercube", "dimension", dimension, "0 <= d <= 24 (n = 2^d)");
  const int n = 1 << dimension;
  std::vector<std::pair<int, int>> e;
  for (int v = 0; v < n; ++v)
    for (int b = 0; b < dimension; ++b)
      if (!(v & (1 << b))) e.emplace_back(v, v | (1 << b));
  return Graph::from_edges(n, e);
}

Graph exponential_graph(int n) {
  require(n >= 1, "topology exponential", "n", n, "n >= 1");
  std::vector<std::pair<int, int>> e;
  for (long long step = 1; step < n; step *= 2)
    for (int i = 0; i < n; ++i) e.emplace_back(i, static_cast<int>((i + step) % n));
  return Graph::from_edges(n, e);
}

Graph complete_bipartite_graph(int left, int right) {
  require(left >= 1, "topology bipartite", "left", left, "left >= 1");
  require(right >= 1, "topology bipartite", "right", right, "right >= 1");
  require(static_cast<long long>(left) * right <= 200000000LL, "topology bipartite", "left*right",
          static_cast<long long>(left) * right, "left * right <= 2e8 edges");
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < left; ++i)
    for (int j = 0; j < right; ++j) e.emplace_back(i, left + j);
  return Graph::from_edges(left + right, e);
}

namespace {

template <class Sample>
RandomGraph sample_until(const char* source, const RandomGraphOptions& o, Sample&& sample) {
  require(o.max_attempts >= 1, source, "max_attempts", o.max_attempts, "max_attempts >= 1");
  RandomGraph r;
  for (r.attempts = 1;; ++r.attempts) {
    r.graph = sample();
    if (!o.require_connected || is_connected(r.graph)) return r;
    if (r.attempts >= o.max_attempts)
      throw InvalidInput(source, "attempts", "", str(r.attempts),
                         "a connected sample within --max-attempts (raise it, or the edge probability / radius)");
  }
}

}  // namespace

RandomGraph erdos_renyi_graph(int n, double p, std::uint64_t seed, const RandomGraphOptions& options) {
  const char* source = "topology erdos-renyi";
  require(n >= 1, source, "n", n, "n >= 1");
  require(n <= 50000, source, "n", n, "n <= 50000 (every pair is drawn: O(n^2); use random-geometric for larger n)");
  if (!(p >= 0.0 && p <= 1.0)) throw InvalidInput(source, "p", "", format_value(p), "0 <= p <= 1");
  Rng rng(seed);
  // Keep (i, j) iff the 53-bit draw k satisfies k < p 2^53: both sides are exact doubles.
  const double threshold = p * 0x1.0p53;
  return sample_until(source, options, [&] {
    std::vector<std::pair<int, int>> e;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (static_cast<double>(rng.next() >> 11) < threshold) e.emplace_back(i, j);
    return Graph::from_edges(n, e);
  });
}

RandomGraph random_geometric_graph(int n, double radius, std::uint64_t seed, const RandomGraphOptions& options) {
  const char* source = "topology random-geometric";
  require(n >= 1, source, "n", n, "n >= 1");
  if (!(radius >= 0.0 && std::isfinite(radius)))
    throw InvalidInput(source, "radius", "", format_value(radius), "0 <= r < inf");
  Rng rng(seed);
  const auto un = static_cast<std::size_t>(n);
  // Cells of side >= radius (at most ~n of them), so neighbours lie in the 3 x 3 block.
  long long cells = radius > 0 ? static_cast<long long>(std::floor(1.0 / radius)) : 1;
  cells = std::clamp(cells, 1LL, std::max(1LL, static_cast<long long>(std::sqrt(static_cast<double>(n)))));
  const double r2 = radius * radius;
  return sample_until(source, options, [&] {
    std::vector<double> x(un), y(un);
    for (std::size_t i = 0; i < un; ++i) {
      x[i] = rng.uniform01();
      y[i] = rng.uniform01();
    }
    const auto cell_of = [&](double c) {
      return std::min(cells - 1, static_cast<long long>(c * static_cast<double>(cells)));
    };
    const auto ncell = static_cast<std::size_t>(cells * cells);
    std::vector<std::int64_t> start(ncell + 1, 0);
    std::vector<std::size_t> key(un);
    for (std::size_t i = 0; i < un; ++i) {
      key[i] = static_cast<std::size_t>(cell_of(y[i]) * cells + cell_of(x[i]));
      ++start[key[i] + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<int> members(un);
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < un; ++i) members[static_cast<std::size_t>(fill[key[i]]++)] = static_cast<int>(i);
    std::vector<std::pair<int, int>> e;
    for (std::size_t i = 0; i < un; ++i) {
      const long long cx = cell_of(x[i]), cy = cell_of(y[i]);
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dx = -1; dx <= 1; ++dx) {
          const long long gx = cx + dx, gy = cy + dy;
          if (gx < 0 || gy < 0 || gx >= cells || gy >= cells) continue;
          const auto c = static_cast<std::size_t>(gy * cells + gx);
          for (std::int64_t k = start[c]; k < start[c + 1]; ++k) {
            const int j = members[static_cast<std::size_t>(k)];
            if (j <= static_cast<int>(i)) continue;
            const double ddx = x[i] - x[static_cast<std::size_t>(j)], ddy = y[i] - y[static_cast<std::size_t>(j)];
            if (ddx * ddx + ddy * ddy <= r2) e.emplace_back(static_cast<int>(i), j);
          }
        }
    }
    return Graph::from_edges(n, e);
  });
}

const std::vector<std::string>& topology_names() {
  static const std::vector<std::string> names = {"ring",        "complete",        "star",       "path",
                                                 "grid",        "torus",           "hypercube",  "exponential",
                                                 "bipartite",   "paper-dense",     "paper-ring", "paper-bipartite",
                                                 "erdos-renyi", "random-geometric"};
  return names;
}

namespace {

/// rows x cols for grid/torus from (n, rows, cols), any of which may be 0 (= derive).
std::pair<int, int> grid_shape(const TopologySpec& s) {
  int n = s.num_agents, r = s.rows, c = s.cols;
  require(n >= 0, "--agents", "agents", n, "n >= 1");
  require(r >= 0, "--rows", "rows", r, "rows >= 1");
  require(c >= 0, "--cols", "cols", c, "cols >= 1");
  if (r == 0 && c == 0) {
    require(n >= 1, "--agents", "agents", n, "n >= 1, or --rows and --cols");
    r = c = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
    require(static_cast<long long>(r) * c == n, "--agents", "agents", n,
            "a perfect square for a square " + s.name + " (or give --rows/--cols)");
  } else if (r == 0 || c == 0) {
    const int given = r ? r : c;
    require(n >= 1 && n % given == 0, "--agents", "agents", n,
            "a multiple of --" + std::string(r ? "rows" : "cols") + " = " + str(given));
    (r ? c : r) = n / given;
  } else if (n != 0) {
    require(static_cast<long long>(r) * c == n, "--agents", "agents", n,
            "n = rows * cols = " + str(static_cast<long long>(r) * c));
  }
  return {r, c};
}

}  // namespace

Topology make_topology(const TopologySpec& s) {
  const auto& names = topology_names();
  if (std::find(names.begin(), names.end(), s.name) == names.end())
    throw InvalidInput("--topology", "topology", "", s.name, "one of " + join(names));
  Topology t;
  t.name = s.name;
  int n = s.num_agents;
  if (s.name.rfind("paper-", 0) == 0 && n == 0) n = 5;  // the paper's experiments use n = 5
  const bool shaped = s.name == "grid" || s.name == "torus";
  if (!shaped) require(n >= 1, "--agents", "agents", n, "n >= 1 (--agents is required for --topology " + s.name + ")");
  if (s.name == "ring" || s.name == "paper-ring") {
    t.graph = ring_graph(n);
  } else if (s.name == "complete" || s.name == "paper-dense") {
    t.graph = complete_graph(n);
  } else if (s.name == "star") {
    t.graph = star_graph(n);
  } else if (s.name == "path") {
    t.graph = path_graph(n);
  } else if (shaped) {
    const auto [r, c] = grid_shape(s);
    t.graph = s.name == "grid" ? grid_graph(r, c) : torus_graph(r, c);
    t.description = s.name + " " + str(r) + " x " + str(c);
  } else if (s.name == "hypercube") {
    int d = 0;
    while ((1LL << d) < n) ++d;
    require((1LL << d) == n, "--agents", "agents", n, "a power of two for a hypercube (n = 2^d)");
    t.graph = hypercube_graph(d);
  } else if (s.name == "exponential") {
    t.graph = exponential_graph(n);
  } else if (s.name == "bipartite" || s.name == "paper-bipartite") {
    require(n >= 2, "--agents", "agents", n, "n >= 2 for a bipartite graph");
    const int left = s.left > 0 ? s.left : (n + 1) / 2;
    require(left < n, "--left", "left", left, "1 <= left <= n - 1 = " + str(n - 1));
    t.graph = complete_bipartite_graph(left, n - left);
    t.description = s.name + " K_{" + str(left) + "," + str(n - left) + "}";
  } else if (s.name == "erdos-renyi") {
    const double p = s.edge_probability >= 0 ? s.edge_probability
                                             : std::min(1.0, n > 1 ? 2.0 * std::log(static_cast<double>(n)) / n : 1.0);
    auto r = erdos_renyi_graph(n, p, s.seed, s.random);
    t.graph = std::move(r.graph);
    t.attempts = r.attempts;
    t.description = "erdos-renyi G(" + str(n) + ", " + format_value(p) + "), seed " + std::to_string(s.seed);
  } else if (s.name == "random-geometric") {
    const double pi = 3.14159265358979323846;
    const double rad =
        s.radius >= 0 ? s.radius : (n > 1 ? std::sqrt(2.0 * std::log(static_cast<double>(n)) / (pi * n)) : 0.0);
    auto r = random_geometric_graph(n, rad, s.seed, s.random);
    t.graph = std::move(r.graph);
    t.attempts = r.attempts;
    t.description =
        "random-geometric n = " + str(n) + ", r = " + format_value(rad) + ", seed " + std::to_string(s.seed);
  }
  if (s.name == "paper-dense") t.fixed_scheme = "paper";
  if (s.name == "paper-ring") t.fixed_scheme = "uniform";  // (I + A)/3, identical to max-degree on a ring
  if (s.name == "paper-bipartite") t.fixed_scheme = "paper";
  if (t.description.empty()) t.description = s.name + " on " + str(t.graph.num_vertices()) + " agents";
  return t;
}

}  // namespace mdnpg::graph
