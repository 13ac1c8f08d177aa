// Generators for property tests of RL theory (RapidCheck): random small tabular MDPs, softmax
// parameters and policies, graphs and mixing matrices W, with size and validity controls and
// RapidCheck's shrinking to a smallest failing case. These are the generators the project's own
// properties draw (tests/properties), installed as the header-only component mdnpg::testing
// (find_package(mdnpg) with rapidcheck installed), so that a user's property test of their own
// lemma draws the same instances. The Python module has the same generators as Hypothesis
// strategies (mdnpg.strategies).
//
// Every generated value is valid by construction (the models pass tabular's validation, W is
// doubly stochastic on a connected graph when asked), and built from small integers: P(s'|s,a)
// from integer weights 0..9 per row (each row has a nonzero weight), rewards k/4 * reward_scale
// for k in [-4, 4], rho0 from integer weights. RapidCheck shrinks the integers toward 0 and the
// sizes toward their minimum, so a failing case shrinks to few states, few actions, short
// horizons, sparse rows and zero rewards. Use RC_PRE for hypotheses beyond these controls.
#pragma once

#include <rapidcheck.h>

#include <Eigen/Dense>
#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mdnpg/core/graph/topology.hpp"
#include "mdnpg/core/graph/weights.hpp"
#include "mdnpg/tabular/mdp.hpp"
#include "mdnpg/tabular/policy.hpp"

namespace mdnpg::testing {

/// Size and validity controls of a generated MDP.
struct MdpSpace {
  int min_states = 1, max_states = 4;
  int min_actions = 1, max_actions = 3;
  int min_horizon = 1, max_horizon = 5;
  double reward_scale = 1.0;       ///< rewards k/4 * reward_scale, k in [-4, 4]
  bool next_state_rewards = true;  ///< r(s, a, s') (else r(s, a) on every entry of the row)
  bool sparse_rows = true;         ///< rows may have exact zeros (else every P(s'|s,a) > 0)
  double gamma = 0.9;              ///< discount (the horizon is finite; gamma in [0, 1])
};

/// A valid tabular MDP of `space`.
inline rc::Gen<tabular::TabularMdp> gen_mdp(const MdpSpace& space = {}) {
  return rc::gen::exec([space] {
    const int S = *rc::gen::inRange(space.min_states, space.max_states + 1);
    const int A = *rc::gen::inRange(space.min_actions, space.max_actions + 1);
    const int H = *rc::gen::inRange(space.min_horizon, space.max_horizon + 1);
    tabular::MdpBuilder b(S, A, "generated");
    const int lo = space.sparse_rows ? 0 : 1;
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        auto w = *rc::gen::container<std::vector<int>>(static_cast<std::size_t>(S), rc::gen::inRange(lo, 10));
        const int first = *rc::gen::inRange(0, S);
        if (std::all_of(w.begin(), w.end(), [](int x) { return x == 0; })) w[static_cast<std::size_t>(first)] = 1;
        double total = 0;
        for (int x : w) total += x;
        const double row_reward = *rc::gen::inRange(-4, 5) / 4.0 * space.reward_scale;
        for (int t = 0; t < S; ++t) {
          const double r = space.next_state_rewards ? *rc::gen::inRange(-4, 5) / 4.0 * space.reward_scale : row_reward;
          b.add(s, a, t, w[static_cast<std::size_t>(t)] / total, r);
        }
      }
    auto rho = *rc::gen::container<std::vector<int>>(static_cast<std::size_t>(S), rc::gen::inRange(0, 10));
    if (std::all_of(rho.begin(), rho.end(), [](int x) { return x == 0; })) rho[0] = 1;
    double total = 0;
    for (int x : rho) total += x;
    std::vector<double> rho0;
    for (int x : rho) rho0.push_back(x / total);
    return b.initial_distribution(std::move(rho0)).gamma(space.gamma).horizon(H).build();
  });
}

/// Tabular softmax parameters theta (length S A, index s A + a): entries k/4 * scale, k in [-8, 8].
inline rc::Gen<std::vector<double>> gen_theta(int S, int A, double scale = 1.0) {
  return rc::gen::map(rc::gen::container<std::vector<int>>(static_cast<std::size_t>(S) * static_cast<std::size_t>(A),
                                                           rc::gen::inRange(-8, 9)),
                      [scale](const std::vector<int>& k) {
                        std::vector<double> th;
                        for (int x : k) th.push_back(x / 4.0 * scale);
                        return th;
                      });
}

/// A tabular softmax policy on S states and A actions with parameters from gen_theta.
inline rc::Gen<tabular::SoftmaxPolicy<double>> gen_policy(int S, int A, double scale = 1.0) {
  return rc::gen::map(gen_theta(S, A, scale), [S, A](std::vector<double> th) {
    return tabular::SoftmaxPolicy<double>(tabular::SoftmaxParametrization::tabular(S, A), std::move(th));
  });
}

/// Size and validity controls of a generated graph.
struct GraphSpace {
  int min_agents = 1, max_agents = 8;
  bool connected = true;  ///< a random spanning tree (parent of i in [0, i)) first, then extra edges
};

/// A graph of `space`: with `connected` a spanning tree plus up to n(n-1)/2 extra edges (repeats
/// and self-loops are dropped by Graph::from_edges).
inline rc::Gen<graph::Graph> gen_graph(const GraphSpace& space = {}) {
  return rc::gen::exec([space] {
    const int n = *rc::gen::inRange(space.min_agents, space.max_agents + 1);
    std::vector<std::pair<int, int>> e;
    if (space.connected)
      for (int i = 1; i < n; ++i) e.emplace_back(*rc::gen::inRange(0, i), i);
    const int extra = *rc::gen::inRange(0, n * (n - 1) / 2 + 1);
    for (int k = 0; k < extra; ++k) e.emplace_back(*rc::gen::inRange(0, n), *rc::gen::inRange(0, n));
    return graph::Graph::from_edges(n, e, "generated");
  });
}

/// A mixing matrix W on a generated graph with one of the symmetric, doubly stochastic schemes
/// (Metropolis, lazy Metropolis, max-degree; not "uniform", which is doubly stochastic only on
/// regular graphs): the W the paper's assumptions ask for.
inline rc::Gen<Eigen::MatrixXd> gen_mixing_matrix(const GraphSpace& space = {}) {
  return rc::gen::exec([space] {
    const auto g = *gen_graph(space);
    const auto scheme = *rc::gen::elementOf(std::vector<graph::WeightScheme>{
        graph::WeightScheme::Metropolis, graph::WeightScheme::LazyMetropolis, graph::WeightScheme::MaxDegree});
    return Eigen::MatrixXd(graph::mixing_matrix(g, scheme));
  });
}

}  // namespace mdnpg::testing

namespace rc {
/// rc::gen::arbitrary<TabularMdp>() and RC_GTEST_PROP arguments of these types draw the defaults.
template <>
struct Arbitrary<mdnpg::tabular::TabularMdp> {
  static Gen<mdnpg::tabular::TabularMdp> arbitrary() { return mdnpg::testing::gen_mdp(); }
};
template <>
struct Arbitrary<mdnpg::graph::Graph> {
  static Gen<mdnpg::graph::Graph> arbitrary() { return mdnpg::testing::gen_graph(); }
};
}  // namespace rc
