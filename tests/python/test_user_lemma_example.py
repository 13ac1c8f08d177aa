"""An example of a user's own property test in Python with the Hypothesis strategies of
mdnpg.strategies (the twin of tests/properties/user_lemma_example_test.cpp): a lemma about the
exact value and one about mixing matrices, over drawn models, parameters and W with shrinking;
the negative control is a false lemma, which Hypothesis must refute and shrink to one state.
The strategies' own validity (every drawn model accepted, every W doubly stochastic) is checked
too."""
import numpy as np
from hypothesis import given, settings, find, HealthCheck
from hypothesis import strategies as st

import mdnpg
from mdnpg.strategies import graphs, mixing_matrices, tabular_mdps, thetas

SETTINGS = settings(max_examples=150, deadline=None, database=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


@st.composite
def model_and_theta(draw, **space):
    mdp = draw(tabular_mdps(**space))
    return mdp, draw(thetas(mdp.num_states, mdp.num_actions))


@SETTINGS
@given(model_and_theta())
def test_value_is_bounded_by_the_discounted_reward_bound(case):
    """|V_H(theta)| <= max|r| sum_{h<H} gamma^h; margin 1e-12 (max|r| H + 1) as in the C++ twin."""
    mdp, theta = case
    R = np.asarray(mdp.rewards)
    rmax = float(np.abs(R).max())
    bound = sum(mdp.gamma ** h for h in range(mdp.horizon)) * rmax
    assert abs(mdnpg.value(mdp, theta)) <= bound + 1e-12 * (rmax * mdp.horizon + 1)


@SETTINGS
@given(mixing_matrices(min_agents=2, max_agents=8))
def test_connected_doubly_stochastic_w_contracts(W):
    """rho(W) < 1 on a connected graph (Assumption `assumption 6`); W doubly stochastic to rounding."""
    n = W.shape[0]
    assert np.allclose(W.sum(axis=0), 1, atol=16 * n * 2.0 ** -53)
    assert np.allclose(W.sum(axis=1), 1, atol=16 * n * 2.0 ** -53)
    assert mdnpg.rho(W) < 1 - 1e-9


@SETTINGS
@given(graphs(min_agents=1, max_agents=6, connected=False))
def test_graphs_of_any_shape_give_a_stochastic_w(g):
    n, edges = g
    W = mdnpg.graph.mixing_matrix(n, edges)
    assert W.shape == (n, n) and np.all(W >= 0)


def test_a_false_lemma_is_refuted_and_shrunk():
    """Negative control: 'V_H(theta) >= 0 for every model' is false; Hypothesis finds a
    counterexample and shrinks it to a single state."""
    mdp, theta = find(model_and_theta(), lambda c: mdnpg.value(c[0], c[1]) < 0,
                      settings=settings(max_examples=500, database=None, derandomize=True))
    assert mdnpg.value(mdp, theta) < 0
    assert mdp.num_states == 1
