"""mdnpg.graph: communication graphs, mixing matrices W and the spectral quantity rho (lib/graph).

    rho(W)                          ||W - 11^T/n||_2 (eq. `def rho`), Jacobi SVD
    topology(name, n, weights=None) W of a named topology with a weight scheme (numpy n x n)
    mixing_matrix(n, edges, weights="metropolis")  W of the graph with these edges
    analyze(W)                      the report of `mdnpg graph --matrix W.json --json`, as a dict
    topology_names(), weight_schemes()
"""

import json as _json

from mdnpg._mdnpg.graph import mixing_matrix, rho, topology, topology_names, weight_schemes
from mdnpg._mdnpg.graph import _analyze_json

__all__ = ["rho", "topology", "mixing_matrix", "analyze", "topology_names", "weight_schemes"]


def analyze(W, engine="auto", seed=0, contraction_steps=50, tol=1e-10):
    """The analysis of a mixing matrix W, as `mdnpg graph --matrix W.json --json --seed SEED` reports it.

    Returns a dict with the keys of that report (README.md, lib/GRAPHS.md), among them:
      rho                      ||W - 11^T/n||_2 (eq. `def rho`, Assumption `assumption 6`)
      rho_lower, rho_upper     its certified bracket
      one_minus_rho_squared    1 - rho^2 (and one_minus_rho_squared_bracket)
      spectral_radius, slem    of W - J/n, and the second-largest eigenvalue modulus of W
      row_stochastic, column_stochastic, doubly_stochastic, symmetric, nonnegative,
      connected, strongly_connected, primitive, period, gram_irreducible
      rho_below_one, rho_below_one_basis, rho_explanation
      solver, eigenvalues, singular_values, contraction, W
    W: a square n x n array of finite numbers (else ValueError); negative entries and a
    disconnected support are analysed and reported (the program refuses them without
    --allow-negative / --allow-disconnected). engine: "dense", "sparse" (Lanczos) or "auto".
    """
    return _json.loads(_analyze_json(W, engine, seed, contraction_steps, tol))
