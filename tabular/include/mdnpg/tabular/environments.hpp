// Built-in environments, deterministic (from a seed where they are random): Garnet, the paper's
// 10x10 GridWorld (§`singleagent`) and its five-map multi-task variant (§`sec: multiagent`), a
// cooperative-navigation grid (collaborative RL), and a discretised MountainCar.
// The GridWorld maps are those of the paper's released code (tests/data/reference/); the
// tests compare the built-in copies with those files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mdnpg/tabular/factored.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/multi_agent.hpp"

namespace mdnpg::tabular {

/// Garnet(S, A, b) (Archibald et al. 1995): for every (s, a), b distinct next states drawn
/// uniformly, probabilities from b - 1 sorted uniform cut points of [0, 1]; rewards uniform on
/// [-1, 1] per (s, a) (or per (s, a, s') when `reward_on_next_state`); rho0 uniform.
struct GarnetOptions {
  int num_states = 10;
  int num_actions = 3;
  int branching = 3;
  double gamma = 0.9;
  int horizon = 10;
  bool reward_on_next_state = false;
  std::uint64_t seed = 0;
};
TabularMdp garnet(const GarnetOptions& o);

/// A 10x10 GridWorld map: cell (row, col), row 0 at the top; state = row * cols + col.
struct GridMap {
  std::string name;
  int rows = 10, cols = 10;
  std::vector<std::string> cells;  ///< rows strings of 'T' free, 'G' goal, 'O' obstacle
  bool start_uniform = false;      ///< start uniform over free cells, else at `start`
  int start_row = 0, start_col = 0;
};

/// How GridWorld rewards are scaled: the paper's raw values (they reach +-10, outside the
/// assumed [-1, 1]) or divided by the largest |r| of the map so that r lies in [-1, 1].
enum class RewardScale { Paper, Unit };

/// GridWorld as in the paper's released code (tests/data/reference/README.md): actions
/// 0 up, 1 down, 2 left, 3 right; a move off the grid stays; reward on arriving at a cell
/// -0.1 x (Euclidean distance to the goal), plus 10 on reaching the goal, minus 10 on entering an
/// obstacle (our reading: the distance term is added in both cases, as the paper's "-0.1 x
/// distance +- 10" says); goal and obstacles are absorbing with zero reward. gamma 0.99, H 100.
TabularMdp gridworld(const GridMap& map, RewardScale scale = RewardScale::Paper, double gamma = 0.99,
                     int horizon = 100);
/// The single-agent map (random start over free cells) and the five multi-task maps (start (0,0)).
GridMap gridworld_paper_map();
GridMap gridworld_multitask_map(int i);  ///< i in 0..4
MultiTaskModel gridworld_multitask(RewardScale scale = RewardScale::Paper, double gamma = 0.99, int horizon = 100);
/// Parses the map text format of the reference files ('#' comments, rows of T/G/O).
GridMap parse_grid_map(const std::string& text, const std::string& source);

/// Cooperative navigation on a rows x cols grid: n agents, agent i must reach landmark i.
/// Joint state = the tuple of positions (cells^n, agent 1 most significant), joint action
/// = one of 5 moves per agent (0 stay, 1 up, 2 down, 3 left, 4 right; off-grid moves stay).
/// With probability `slip` an agent's move is replaced by "stay" (independently per agent).
/// Reward of agent i on arriving: -0.5 * dist_i / max_dist - 0.5 * [another agent is in agent i's
/// cell] (a collision; Collision::AnyOther), or - 0.5/(n-1) * #{j != i in agent i's cell}
/// (Collision::PerPair: a sum of pairwise terms, the same for n = 2), so r_i lies in [-1, 0].
/// Landmarks are drawn from `seed` (distinct cells) unless given; all agents start at cell
/// 0 ... n-1 (row-major) unless `start_uniform`.
enum class Collision { AnyOther, PerPair };
struct CoopNavOptions {
  int rows = 3, cols = 3, num_agents = 2;
  double slip = 0.1;
  double gamma = 0.95;
  int horizon = 20;
  bool start_uniform = false;
  std::vector<int> landmarks;  ///< cells; empty = drawn from seed
  std::uint64_t seed = 0;
  Collision collision = Collision::AnyOther;
};
CollaborativeModel cooperative_navigation(const CoopNavOptions& o);
/// The same task with local observations as a factored model (factored.hpp): agent i on the
/// grid chain with u_i = -0.5 dist_i / max_dist on arrival, a pair term -0.5/(n-1) [s_i' = s_j']
/// for both agents of every pair, rho0 the product of the start cells (or uniform). Needs
/// Collision::PerPair for n >= 3 (AnyOther is not a sum of pairwise terms). No joint space is
/// built, so n is bounded by the cells only (n <= rows * cols).
FactoredModel cooperative_navigation_factored(const CoopNavOptions& o);

/// MountainCar (Moore 1990; the Gym dynamics v' = clip(v + 0.001 (a - 1) - 0.0025 cos(3 p)),
/// p' = clip(p + v'), v' = 0 at the left wall) on a position x velocity grid of bins, plus one
/// absorbing goal state (p' >= 0.5). P(s'|s,a) is the fraction of a k x k lattice of points
/// inside bin s whose successor falls in bin s' (deterministic; no sampling). Reward -1 per step
/// outside the goal (already in [-1, 1]); rho0: p uniform on [-0.6, -0.4], v = 0.
struct MountainCarOptions {
  int position_bins = 12, velocity_bins = 12, lattice = 4;
  double gamma = 0.99;
  int horizon = 200;
};
TabularMdp mountain_car(const MountainCarOptions& o);

}  // namespace mdnpg::tabular
