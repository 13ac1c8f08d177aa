#include "mdnpg/tabular/environments.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/random.hpp"

namespace mdnpg::tabular {
namespace {
using detail::uz;

// The maps of the paper's released code, copied from tests/data/reference/*.txt
// (tests/tabular/environments_test.cpp compares them with those files).
const char* const kPaperMap[10] = {"TTTTTTTTTT", "TTTTTTTTTT", "TTTTOTTTTT", "TTTGTOTTTT", "TTTTTTTTTT",
                                   "TTTTTTTTTT", "TTTTTTTTTT", "TTTTTTOTTO", "TTTTTTTTOT", "TTTTTTTTTT"};
const char* const kTaskMaps[5][10] = {{"TTTTTTTTTT", "TTTTTTTTTT", "TTTTOTTTTT", "TTTOTOTTTT", "TTTTTTTTTT",
                                       "GTTTTTTTTT", "TTTTTTTTTT", "TTTTTTOTTO", "TTTTTTTTTT", "TTTTTTTTTT"},
                                      {"TTTTTTTTTT", "TTTTTTTOTT", "TTTTTTTTTT", "TTTTTTTTTT", "TTOTTTTOTT",
                                       "TTOTTTTTGT", "TTTTTTTTTT", "TTTTTTTTTO", "TTTTTTTTTT", "TTTTTTTTTT"},
                                      {"TTTTTTTTTT", "TTTTTTTTTT", "TOTTTTTTTT", "TTTTTTTTTT", "TTTTTOTTTT",
                                       "TTTTOTTTTT", "TTOTTTTTTT", "TTTTTTTTTT", "TTTTTTTOGT", "TTTTTTTTTT"},
                                      {"TTTTTTTTTT", "TTTTTTTTTT", "TTTTTTTTTT", "TTTTTTTTOT", "TTTTTTTTTT",
                                       "TTTOTTTOTT", "TTTTTTTTTT", "TTTTTTTTTT", "OTTTTTTTTG", "TTTTTTTTTO"},
                                      {"TTTTTTTTTT", "TTTTTTTTOT", "TTTTTTTTTO", "TTTTTTTTTT", "TTTTTTTTTT",
                                       "TTTTTTTTTT", "TTTTTTTTTT", "TTTTTGTOOO", "TTTTTTTTTT", "TTTTTTTTTT"}};
}  // namespace

TabularMdp garnet(const GarnetOptions& o) {
  const std::string src = "garnet";
  if (o.num_states < 1) throw InvalidInput(src, "num_states", "", std::to_string(o.num_states), ">= 1");
  if (o.num_actions < 1) throw InvalidInput(src, "num_actions", "", std::to_string(o.num_actions), ">= 1");
  if (o.branching < 1 || o.branching > o.num_states)
    throw InvalidInput(src, "branching", "", std::to_string(o.branching),
                       "1 <= branching <= num_states = " + std::to_string(o.num_states));
  Rng rng(o.seed);
  MdpBuilder b(o.num_states, o.num_actions, src);
  std::vector<int> perm(uz(o.num_states));
  std::vector<double> cuts(uz(o.branching));
  for (int s = 0; s < o.num_states; ++s)
    for (int a = 0; a < o.num_actions; ++a) {
      // b distinct next states: a partial Fisher-Yates shuffle.
      for (int i = 0; i < o.num_states; ++i) perm[uz(i)] = i;
      for (int i = 0; i < o.branching; ++i) {
        const int j = i + static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(o.num_states - i)));
        std::swap(perm[uz(i)], perm[uz(j)]);
      }
      for (int i = 0; i + 1 < o.branching; ++i) cuts[uz(i)] = rng.uniform01();
      std::sort(cuts.begin(), cuts.begin() + (o.branching - 1));
      const double r_sa = rng.uniform(-1.0, 1.0);
      double prev = 0.0, used = 0.0;
      for (int i = 0; i < o.branching; ++i) {
        double p = (i + 1 < o.branching) ? cuts[uz(i)] - prev : 1.0 - used;
        if (i + 1 < o.branching) prev = cuts[uz(i)];
        used += p;
        const double r = o.reward_on_next_state ? rng.uniform(-1.0, 1.0) : r_sa;
        b.add(s, a, perm[uz(i)], p, r);
      }
    }
  std::vector<double> rho0(uz(o.num_states), 1.0 / o.num_states);
  return b.initial_distribution(std::move(rho0))
      .gamma(o.gamma)
      .horizon(o.horizon)
      .name("garnet(S=" + std::to_string(o.num_states) + ",A=" + std::to_string(o.num_actions) +
            ",b=" + std::to_string(o.branching) + ",seed=" + std::to_string(o.seed) + ")")
      .build();
}

GridMap parse_grid_map(const std::string& text, const std::string& source) {
  GridMap m;
  m.name = source;
  m.cells.clear();
  std::istringstream is(text);
  std::string line;
  int lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    for (std::size_t c = 0; c < line.size(); ++c)
      if (line[c] != 'T' && line[c] != 'G' && line[c] != 'O')
        throw InvalidInput(source, "line " + std::to_string(lineno), format_index({static_cast<long long>(c)}),
                           std::string("'") + (std::isprint(static_cast<unsigned char>(line[c])) ? line[c] : '?') + "'",
                           "a map cell is T (free), G (goal) or O (obstacle)");
    if (!m.cells.empty() && line.size() != m.cells[0].size())
      throw InvalidInput(source, "line " + std::to_string(lineno), "", std::to_string(line.size()) + " cells",
                         "every row as long as the first (" + std::to_string(m.cells[0].size()) + ")");
    m.cells.push_back(line);
  }
  if (m.cells.empty()) throw InvalidInput(source, "map", "", "no rows", "at least one row of T/G/O");
  m.rows = static_cast<int>(m.cells.size());
  m.cols = static_cast<int>(m.cells[0].size());
  return m;
}

TabularMdp gridworld(const GridMap& map, RewardScale scale, double gamma, int horizon) {
  const int R = map.rows, C = map.cols, S = R * C;
  int goals = 0, gr = 0, gc = 0;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c)
      if (map.cells[uz(r)][uz(c)] == 'G') {
        ++goals;
        gr = r;
        gc = c;
      }
  if (goals != 1) throw InvalidInput(map.name, "map", "", std::to_string(goals) + " goal cells", "exactly one G");
  const auto cell = [&](int r, int c) { return map.cells[uz(r)][uz(c)]; };
  const auto terminal = [&](int r, int c) { return cell(r, c) != 'T'; };
  const auto arrive_reward = [&](int r, int c) {
    double x = -0.1 * std::hypot(double(r - gr), double(c - gc));
    if (cell(r, c) == 'G') x += 10.0;
    if (cell(r, c) == 'O') x -= 10.0;
    return x;
  };
  double max_abs = 0.0;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) max_abs = std::max(max_abs, std::abs(arrive_reward(r, c)));
  const double k = scale == RewardScale::Unit ? 1.0 / max_abs : 1.0;
  MdpBuilder b(S, 4, map.name);
  const int dr[4] = {-1, 1, 0, 0}, dc[4] = {0, 0, -1, 1};
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) {
      const int s = r * C + c;
      for (int a = 0; a < 4; ++a) {
        if (terminal(r, c)) {
          b.add(s, a, s, 1.0, 0.0);  // absorbing, zero reward: the episode has ended
          continue;
        }
        const int nr = std::clamp(r + dr[a], 0, R - 1), nc = std::clamp(c + dc[a], 0, C - 1);
        b.add(s, a, nr * C + nc, 1.0, k * arrive_reward(nr, nc));
      }
    }
  std::vector<double> rho0(uz(S), 0.0);
  if (map.start_uniform) {
    int free_cells = 0;
    for (int s = 0; s < S; ++s) free_cells += !terminal(s / C, s % C);
    for (int s = 0; s < S; ++s) rho0[uz(s)] = terminal(s / C, s % C) ? 0.0 : 1.0 / free_cells;
  } else {
    if (map.start_row < 0 || map.start_row >= R || map.start_col < 0 || map.start_col >= C)
      throw InvalidInput(map.name, "start", "", std::to_string(map.start_row) + "," + std::to_string(map.start_col),
                         "a cell of the grid");
    rho0[uz(map.start_row * C + map.start_col)] = 1.0;
  }
  return b.initial_distribution(std::move(rho0))
      .gamma(gamma)
      .horizon(horizon)
      .name(map.name + (scale == RewardScale::Unit ? " (unit rewards)" : ""))
      .build();
}

GridMap gridworld_paper_map() {
  GridMap m;
  m.name = "gridworld";
  m.cells.assign(std::begin(kPaperMap), std::end(kPaperMap));
  m.start_uniform = true;
  return m;
}

GridMap gridworld_multitask_map(int i) {
  if (i < 0 || i > 4) throw InvalidInput("gridworld", "map", "", std::to_string(i), "0 <= map <= 4");
  GridMap m;
  m.name = "gridworld-map" + std::to_string(i);
  m.cells.assign(std::begin(kTaskMaps[i]), std::end(kTaskMaps[i]));
  m.start_uniform = false;
  return m;
}

MultiTaskModel gridworld_multitask(RewardScale scale, double gamma, int horizon) {
  std::vector<TabularMdp> tasks;
  for (int i = 0; i < 5; ++i) tasks.push_back(gridworld(gridworld_multitask_map(i), scale, gamma, horizon));
  return MultiTaskModel(std::move(tasks), "gridworld-multitask");
}

namespace {
/// The validated landmarks of a cooperative-navigation task (drawn from the seed unless given).
std::vector<int> coop_nav_landmarks(const CoopNavOptions& o, const std::string& src) {
  if (o.rows < 1 || o.cols < 1)
    throw InvalidInput(src, "rows x cols", "", std::to_string(o.rows) + "x" + std::to_string(o.cols), ">= 1 each");
  const int cells = o.rows * o.cols, n = o.num_agents;
  if (n < 1 || n > cells) throw InvalidInput(src, "num_agents", "", std::to_string(n), "1 <= n <= cells");
  if (!(o.slip >= 0.0 && o.slip <= 1.0)) throw InvalidInput(src, "slip", "", format_value(o.slip), "in [0, 1]");
  std::vector<int> lm = o.landmarks;
  if (lm.empty()) {
    Rng rng(o.seed);
    std::vector<int> perm(uz(cells));
    for (int i = 0; i < cells; ++i) perm[uz(i)] = i;
    for (int i = 0; i < n; ++i) std::swap(perm[uz(i)], perm[uz(i + static_cast<int>(rng.uniform_int(uz(cells - i))))]);
    lm.assign(perm.begin(), perm.begin() + n);
  }
  if (static_cast<int>(lm.size()) != n)
    throw InvalidInput(src, "landmarks", "", std::to_string(lm.size()), "one per agent");
  for (std::size_t i = 0; i < lm.size(); ++i)
    if (lm[i] < 0 || lm[i] >= cells)
      throw InvalidInput(src, "landmarks", format_index({static_cast<long long>(i)}), std::to_string(lm[i]),
                         "a cell index");
  return lm;
}

/// The collision penalty of one agent that shares its cell with `others` agents.
double collision_penalty(const CoopNavOptions& o, int others) {
  if (others == 0) return 0.0;
  return o.collision == Collision::AnyOther ? 0.5 : 0.5 * others / std::max(o.num_agents - 1, 1);
}

/// The cell reached from cell c by move a (0 stay, 1 up, 2 down, 3 left, 4 right; off-grid stays).
int coop_nav_move(const CoopNavOptions& o, int c, int a) {
  static constexpr int dr[5] = {0, -1, 1, 0, 0}, dc[5] = {0, 0, 0, -1, 1};
  const int r = c / o.cols, cc = c % o.cols;
  return std::clamp(r + dr[a], 0, o.rows - 1) * o.cols + std::clamp(cc + dc[a], 0, o.cols - 1);
}

/// The distance term of an agent arriving at cell c with landmark lm: -0.5 dist / max_dist.
double coop_nav_distance_term(const CoopNavOptions& o, int c, int lm) {
  const double max_dist = std::hypot(double(o.rows - 1), double(o.cols - 1));
  const double dist = std::hypot(double(c / o.cols - lm / o.cols), double(c % o.cols - lm % o.cols));
  return -0.5 * (max_dist > 0 ? dist / max_dist : 0.0);
}
}  // namespace

CollaborativeModel cooperative_navigation(const CoopNavOptions& o) {
  const std::string src = "coop-nav";
  const std::vector<int> lm = coop_nav_landmarks(o, src);
  const int cells = o.rows * o.cols, n = o.num_agents;
  long long S_ll = 1;
  for (int i = 0; i < n; ++i) S_ll *= cells;
  long long A_ll = 1;
  for (int i = 0; i < n; ++i) A_ll *= 5;
  if (S_ll * A_ll > 20'000'000)
    throw InvalidInput(src, "cells^n * 5^n", "", std::to_string(S_ll * A_ll), "<= 2e7 state-action pairs");
  const int S = static_cast<int>(S_ll), A = static_cast<int>(A_ll);
  const auto decode = [&](int code, int base, int len) {
    std::vector<int> v(uz(len));
    for (int i = len - 1; i >= 0; --i) {
      v[uz(i)] = code % base;
      code /= base;
    }
    return v;
  };
  MdpBuilder b(S, A, src);
  std::vector<std::vector<double>> rewards(uz(n));
  // Entries are added in (s, a, s') order and each (s, a) row's outcomes merged, so that the
  // builder's CSR order equals insertion order and per-agent rewards line up with entries.
  std::vector<std::pair<int, double>> outcomes;
  for (int s = 0; s < S; ++s) {
    const auto pos = decode(s, cells, n);
    for (int a = 0; a < A; ++a) {
      const auto act = decode(a, 5, n);
      outcomes.clear();
      // Enumerate the 2^n slip patterns (each agent's move kept or replaced by stay).
      for (int mask = 0; mask < (1 << n); ++mask) {
        double p = 1.0;
        int code = 0;
        for (int i = 0; i < n; ++i) {
          const bool slipped = (mask >> i) & 1;
          p *= slipped ? o.slip : 1.0 - o.slip;
          code = code * cells + coop_nav_move(o, pos[uz(i)], slipped ? 0 : act[uz(i)]);
        }
        if (p == 0.0) continue;
        outcomes.emplace_back(code, p);
      }
      std::sort(outcomes.begin(), outcomes.end());
      std::size_t w = 0;
      for (std::size_t k = 0; k < outcomes.size(); ++k) {
        if (w > 0 && outcomes[w - 1].first == outcomes[k].first)
          outcomes[w - 1].second += outcomes[k].second;
        else
          outcomes[w++] = outcomes[k];
      }
      outcomes.resize(w);
      // A merged probability is a sum of at most 2^n products: it can exceed 1 by rounding (2^n u at
      // most) when every slip pattern leads to one joint cell (all agents staying); the exact value is 1.
      for (auto& oc : outcomes) oc.second = std::min(oc.second, 1.0);
      for (const auto& [next, p] : outcomes) {
        const auto np = decode(next, cells, n);
        for (int i = 0; i < n; ++i) {
          const int c = np[uz(i)];
          int others = 0;
          for (int j = 0; j < n; ++j) others += (j != i && np[uz(j)] == c) ? 1 : 0;
          rewards[uz(i)].push_back(coop_nav_distance_term(o, c, lm[uz(i)]) - collision_penalty(o, others));
        }
        b.add(s, a, next, p, 0.0);
      }
    }
  }
  std::vector<double> rho0(uz(S), 0.0);
  if (o.start_uniform) {
    std::fill(rho0.begin(), rho0.end(), 1.0 / S);
  } else {
    int code = 0;
    for (int i = 0; i < n; ++i) code = code * cells + i;
    rho0[uz(code)] = 1.0;
  }
  const TabularMdp joint = b.initial_distribution(std::move(rho0)).gamma(o.gamma).horizon(o.horizon).name(src).build();
  return CollaborativeModel(
      joint, std::vector<int>(uz(n), 5), std::move(rewards),
      "coop-nav(" + std::to_string(o.rows) + "x" + std::to_string(o.cols) + ",n=" + std::to_string(n) + ")");
}

FactoredModel cooperative_navigation_factored(const CoopNavOptions& o) {
  const std::string src = "coop-nav-factored";
  const std::vector<int> lm = coop_nav_landmarks(o, src);
  const int cells = o.rows * o.cols, n = o.num_agents;
  if (o.collision == Collision::AnyOther && n >= 3)
    throw InvalidInput(src, "collision", "", "any-other",
                       "per-pair for n >= 3 (a collision with any other agent is not a sum of pairwise terms)");
  // Agent 0's chain (rewards 0); each agent's chain shares its dynamics, with its own u_i and rho0.
  MdpBuilder b(cells, 5, src);
  for (int c = 0; c < cells; ++c)
    for (int a = 0; a < 5; ++a) {
      const int to = coop_nav_move(o, c, a);
      if (to == c) {
        b.add(c, a, c, 1.0, 0.0);
      } else {
        b.add(c, a, std::min(c, to), c < to ? o.slip : 1.0 - o.slip, 0.0);
        b.add(c, a, std::max(c, to), c < to ? 1.0 - o.slip : o.slip, 0.0);
      }
    }
  std::vector<double> rho_uniform(uz(cells), 1.0 / cells);
  const TabularMdp grid = b.initial_distribution(rho_uniform).gamma(o.gamma).horizon(o.horizon).name(src).build();
  std::vector<TabularMdp> local;
  for (int i = 0; i < n; ++i) {
    std::vector<double> u(uz(grid.num_entries()));
    for (std::int64_t e = 0; e < grid.num_entries(); ++e)
      u[uz(e)] = coop_nav_distance_term(o, grid.next_state(e), lm[uz(i)]);
    std::vector<double> rho0 = rho_uniform;
    if (!o.start_uniform) {
      rho0.assign(uz(cells), 0.0);
      rho0[uz(i)] = 1.0;
    }
    local.push_back(grid.with_rewards(std::move(u), src + " agent " + std::to_string(i), src)
                        .with_initial_distribution(std::move(rho0), src));
  }
  std::vector<PairTerm> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      PairTerm pt{i, j, std::vector<double>(uz(cells) * uz(cells), 0.0), {}};
      for (int c = 0; c < cells; ++c) pt.reward_i[uz(c) * uz(cells) + uz(c)] = -collision_penalty(o, 1);
      pt.reward_j = pt.reward_i;
      pairs.push_back(std::move(pt));
    }
  return FactoredModel(
      std::move(local), std::move(pairs),
      "coop-nav-factored(" + std::to_string(o.rows) + "x" + std::to_string(o.cols) + ",n=" + std::to_string(n) + ")");
}

TabularMdp mountain_car(const MountainCarOptions& o) {
  const std::string src = "mountaincar";
  const int Np = o.position_bins, Nv = o.velocity_bins, K = o.lattice;
  if (Np < 2 || Nv < 2) throw InvalidInput(src, "bins", "", std::to_string(Np) + "x" + std::to_string(Nv), ">= 2 each");
  if (K < 1) throw InvalidInput(src, "lattice", "", std::to_string(K), ">= 1");
  const double pmin = -1.2, pmax = 0.6, vmax = 0.07, goal = 0.5;
  const double wp = (pmax - pmin) / Np, wv = 2 * vmax / Nv;
  const int S = Np * Nv + 1, G = Np * Nv;  // last state: the absorbing goal
  const auto bin = [&](double p, double v) {
    const int ip = std::clamp(static_cast<int>(std::floor((p - pmin) / wp)), 0, Np - 1);
    const int iv = std::clamp(static_cast<int>(std::floor((v + vmax) / wv)), 0, Nv - 1);
    return ip * Nv + iv;
  };
  MdpBuilder b(S, 3, src);
  std::vector<int> count(uz(S));
  for (int ip = 0; ip < Np; ++ip)
    for (int iv = 0; iv < Nv; ++iv) {
      const int s = ip * Nv + iv;
      for (int a = 0; a < 3; ++a) {
        std::fill(count.begin(), count.end(), 0);
        for (int x = 0; x < K; ++x)
          for (int y = 0; y < K; ++y) {
            const double p = pmin + (ip + (x + 0.5) / K) * wp, v = -vmax + (iv + (y + 0.5) / K) * wv;
            double v2 = std::clamp(v + 0.001 * (a - 1) - 0.0025 * std::cos(3 * p), -vmax, vmax);
            const double p2 = std::clamp(p + v2, pmin, pmax);
            if (p2 == pmin && v2 < 0) v2 = 0.0;
            ++count[uz(p2 >= goal ? G : bin(p2, v2))];
          }
        for (int t = 0; t < S; ++t)
          if (count[uz(t)]) b.add(s, a, t, static_cast<double>(count[uz(t)]) / (K * K), -1.0);
      }
    }
  for (int a = 0; a < 3; ++a) b.add(G, a, G, 1.0, 0.0);
  // rho0: p ~ U[-0.6, -0.4], v = 0: the mass of each position bin's overlap with [-0.6, -0.4].
  std::vector<double> rho0(uz(S), 0.0);
  const int iv0 = bin(0.0, 0.0) % Nv;
  for (int ip = 0; ip < Np; ++ip) {
    const double lo = std::max(pmin + ip * wp, -0.6), hi = std::min(pmin + (ip + 1) * wp, -0.4);
    if (hi > lo) rho0[uz(ip * Nv + iv0)] = (hi - lo) / 0.2;
  }
  double sum = 0.0;
  for (double x : rho0) sum += x;
  for (double& x : rho0) x /= sum;  // removes the rounding of the overlap lengths
  return b.initial_distribution(std::move(rho0))
      .gamma(o.gamma)
      .horizon(o.horizon)
      .name("mountaincar(" + std::to_string(Np) + "x" + std::to_string(Nv) + ")")
      .build();
}

}  // namespace mdnpg::tabular
