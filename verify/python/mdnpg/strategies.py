"""mdnpg.strategies: Hypothesis strategies for property tests of RL theory, the same generators
as the C++ component mdnpg::testing (lib/include/mdnpg/testing/generators.hpp) draws.

    tabular_mdps(min_states=1, max_states=4, min_actions=1, max_actions=3, min_horizon=1,
                 max_horizon=5, reward_scale=1.0, next_state_rewards=True, sparse_rows=True,
                 gamma=0.9)                       -> mdnpg.TabularMdp
    thetas(S, A, scale=1.0)                       -> S x A numpy array, entries k/4 * scale, |k| <= 8
    graphs(min_agents=1, max_agents=8, connected=True) -> (n, edges)
    mixing_matrices(min_agents=1, max_agents=8, connected=True, weights=("metropolis",
                    "lazy-metropolis", "max-degree"))   -> n x n numpy W (mdnpg.graph.mixing_matrix)

Every value is valid by construction (the model passes the exact layer's validation, W is
doubly stochastic), built from small integers as in C++: P(s'|s,a) from integer weights 0..9 per
row (never all zero), rewards k/4 * reward_scale with |k| <= 4, rho0 from integer weights.
Hypothesis shrinks the integers toward 0 and the sizes toward their minimum, so a failing case
shrinks to a small model. Needs Hypothesis (Debian: python3-hypothesis).
"""
import numpy as _np
from hypothesis import strategies as _st

from mdnpg._mdnpg import TabularMdp
from mdnpg.graph import mixing_matrix as _mixing_matrix

__all__ = ["tabular_mdps", "thetas", "graphs", "mixing_matrices"]


def _normalised(weights):
    w = _np.asarray(weights, dtype=float)
    return w / w.sum()


@_st.composite
def tabular_mdps(draw, min_states=1, max_states=4, min_actions=1, max_actions=3, min_horizon=1, max_horizon=5,
                 reward_scale=1.0, next_state_rewards=True, sparse_rows=True, gamma=0.9):
    """A valid mdnpg.TabularMdp (rewards r(s,a,s') of shape S x A x S, or r(s,a) of shape S x A)."""
    S = draw(_st.integers(min_states, max_states))
    A = draw(_st.integers(min_actions, max_actions))
    H = draw(_st.integers(min_horizon, max_horizon))
    low = 0 if sparse_rows else 1
    P = _np.zeros((S, A, S))
    for s in range(S):
        for a in range(A):
            w = draw(_st.lists(_st.integers(low, 9), min_size=S, max_size=S))
            if not any(w):
                w[draw(_st.integers(0, S - 1))] = 1
            P[s, a] = _normalised(w)
    k = _st.integers(-4, 4)
    if next_state_rewards:
        R = _np.array(draw(_st.lists(k, min_size=S * A * S, max_size=S * A * S)), dtype=float).reshape(S, A, S)
    else:
        R = _np.array(draw(_st.lists(k, min_size=S * A, max_size=S * A)), dtype=float).reshape(S, A)
    rho = draw(_st.lists(_st.integers(0, 9), min_size=S, max_size=S))
    if not any(rho):
        rho[0] = 1
    return TabularMdp(transitions=P, rewards=R / 4.0 * reward_scale, initial_distribution=_normalised(rho),
                      gamma=gamma, horizon=H)


@_st.composite
def thetas(draw, S, A, scale=1.0):
    """Tabular softmax parameters, an S x A array (parameter index s*A + a)."""
    k = draw(_st.lists(_st.integers(-8, 8), min_size=S * A, max_size=S * A))
    return _np.array(k, dtype=float).reshape(S, A) / 4.0 * scale


@_st.composite
def graphs(draw, min_agents=1, max_agents=8, connected=True):
    """(n, edges): with connected, a random spanning tree (parent of i in [0, i)) plus extra edges."""
    n = draw(_st.integers(min_agents, max_agents))
    edges = [(draw(_st.integers(0, i - 1)), i) for i in range(1, n)] if connected else []
    pair = _st.tuples(_st.integers(0, n - 1), _st.integers(0, n - 1))
    edges += draw(_st.lists(pair, max_size=n * (n - 1) // 2))
    return n, edges


@_st.composite
def mixing_matrices(draw, min_agents=1, max_agents=8, connected=True,
                    weights=("metropolis", "lazy-metropolis", "max-degree")):
    """A doubly stochastic W (numpy n x n) on a drawn graph, with one of the given schemes."""
    n, edges = draw(graphs(min_agents, max_agents, connected))
    return _mixing_matrix(n, edges, draw(_st.sampled_from(list(weights))))
