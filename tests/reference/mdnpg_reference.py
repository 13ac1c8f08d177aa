#!/usr/bin/env python3
"""An outside implementation of Algorithm 1 (MDNPG) and of exact gradient tracking, in numpy.

Written from the paper's Algorithm `alg: moentum pg` and the index convention of NOTATION.md
(theta^1 = W (theta^0 + eta d^0); the record of iteration t holds theta^t, v^t, y^{t+1}, d^t), for
tabular softmax policies pi(a|s) = softmax(theta[s]), parameter index s*A + a.  It shares no code
with the C++ toolkit: the models are read with tests/reference/exact_reference.py's loader, the
sampling uses numpy's generator, the exact quantities come from the numpy dynamic programs below
(forward state distributions, backward Q-values), the preconditioner is a dense numpy solve.

Two uses in the test suite:
  * `run_mdnpg` writes a trace in the pinned format mdnpg-audit-1 for `mdnpg audit`; `bug` injects
    one mistake (BUGS below), each of which the audit must flag;
  * `run_exact_gt` computes the records of `mdnpg run --algorithm exact-gt` (exact gradients,
    H = I) for the pinned command's comparison.

    python3 mdnpg_reference.py trace OUT.json MODEL.json... --W W.json [--bug NAME] [options]
"""

import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exact_reference  # noqa: E402

# One injected mistake each; "none" is the faithful implementation.
BUGS = {
    "none": "faithful",
    "no-importance-weight": "omega = 1 in the momentum estimator (plain STORM-like difference)",
    "momentum-swapped": "beta and 1 - beta exchanged in the momentum estimator",
    "no-tracking-correction": "y^{t+1} = W (y^t + v^t): the -v^{t-1} of eq. gt dropped",
    "mix-after-step": "theta^{t+1} = W theta^t + eta d^t (the step is not mixed)",
    "fisher-stale": "the Fisher matrix of theta^{t-1} preconditions y^{t+1}",
    "baseline-ignored": "the REINFORCE estimator uses b = 0 while the trace declares b",
    "impossible-transition": "one recorded trajectory goes through a transition of probability 0",
    "off-policy-actions": "action 0 at every step, not a draw from pi_theta (the estimators are computed consistently)",
}


class Model:
    """numpy arrays of one agent's model: P[s, a, s'], r[s, a, s'], rho0, gamma, H."""

    def __init__(self, path):
        with open(path) as f:
            m = exact_reference.load_model(json.load(f))
        self.S, self.A, self.H, self.gamma = m.S, m.A, m.H, m.gamma
        self.P = np.array(m.P, dtype=float)
        self.r = np.array(m.r, dtype=float)
        self.rho0 = np.array(m.rho0, dtype=float)
        self.rbar = (self.P * self.r).sum(axis=2)


def policy(theta, S, A):
    x = theta.reshape(S, A)
    x = x - x.max(axis=1, keepdims=True)
    e = np.exp(x)
    return e / e.sum(axis=1, keepdims=True)


def log_policy(theta, S, A):
    x = theta.reshape(S, A)
    m = x.max(axis=1, keepdims=True)
    return x - m - np.log(np.exp(x - m).sum(axis=1, keepdims=True))


def state_distributions(m, pi):
    """d_0..d_{H-1}: d_0 = rho0, d_{h+1}(s') = sum_{s,a} d_h(s) pi(a|s) P(s'|s,a)."""
    d = [m.rho0]
    for _ in range(m.H - 1):
        d.append(np.einsum("s,sa,sat->t", d[-1], pi, m.P))
    return d


def value_and_gradient(m, theta):
    """V(theta) = E sum_{h<H} gamma^h r^h and its gradient by the policy gradient theorem:
    dV/dtheta(s,a) = sum_h gamma^h d_h(s) pi(a|s) (Q_h(s,a) - V_h(s)),
    Q_h = rbar + gamma P V_{h+1}, V_H = 0 (backward), d_h forward."""
    pi = policy(theta, m.S, m.A)
    d = state_distributions(m, pi)
    Vn = np.zeros(m.S)
    grad = np.zeros((m.S, m.A))
    for h in reversed(range(m.H)):
        Q = m.rbar + m.gamma * m.P @ Vn
        Vh = (pi * Q).sum(axis=1)
        grad += (m.gamma ** h) * d[h][:, None] * pi * (Q - Vh[:, None])
        Vn = Vh
    return float(m.rho0 @ Vn), grad.reshape(-1)


def sample_trajectory(m, pi, rng, fixed_action=False):
    s = int(rng.choice(m.S, p=m.rho0))
    states, actions = [s], []
    for _ in range(m.H):
        a = 0 if fixed_action else int(rng.choice(m.A, p=pi[s]))
        s = int(rng.choice(m.S, p=m.P[s, a]))
        actions.append(a)
        states.append(s)
    return {"states": states, "actions": actions}


def score_sum(tau, pi, S, A):
    """sum_h psi(s^h, a^h), psi(s,a) = e_s (x) (e_a - pi_s)."""
    g = np.zeros((S, A))
    for s, a in zip(tau["states"], tau["actions"]):
        g[s] -= pi[s]
        g[s, a] += 1.0
    return g.reshape(-1)


def discounted_return(m, tau):
    st, ac = tau["states"], tau["actions"]
    return sum((m.gamma ** h) * m.r[st[h], ac[h], st[h + 1]] for h in range(len(ac)))


def reinforce(m, tau, theta, b):
    """g(tau | theta) = [sum_h psi(s^h, a^h)] (R(tau) - b)  (eq. grad2)."""
    pi = policy(theta, m.S, m.A)
    return score_sum(tau, pi, m.S, m.A) * (discounted_return(m, tau) - b)


def importance_weight(m, tau, theta_old, theta_new):
    """omega = p(tau | theta_old) / p(tau | theta_new) (eq. important sampling), in log space."""
    lo, ln = log_policy(theta_old, m.S, m.A), log_policy(theta_new, m.S, m.A)
    return math.exp(sum(lo[s, a] - ln[s, a] for s, a in zip(tau["states"], tau["actions"])))


def average_occupancy(m, theta):
    pi = policy(theta, m.S, m.A)
    return np.mean(state_distributions(m, pi), axis=0)


def precondition(kind, eps, m, theta, y, tau):
    """d = H y: (F + eps I)^{-1} y with the exact Fisher blockdiag_s(c_s (diag pi_s - pi_s pi_s^T)),
    the identity, or (F_hat + eps I)^{-1} y with F_hat = (1/H) sum_h psi psi^T of one trajectory."""
    S, A = m.S, m.A
    if kind == "identity":
        return y.copy()
    pi = policy(theta, S, A)
    if kind == "damped":
        c = average_occupancy(m, theta)
        F = np.zeros((S * A, S * A))
        for s in range(S):
            F[s * A:(s + 1) * A, s * A:(s + 1) * A] = c[s] * (np.diag(pi[s]) - np.outer(pi[s], pi[s]))
    else:
        F = np.zeros((S * A, S * A))
        for s, a in zip(tau["states"], tau["actions"]):
            psi = np.zeros(S * A)
            psi[s * A:(s + 1) * A] = -pi[s]
            psi[s * A + a] += 1.0
            F += np.outer(psi, psi) / len(tau["actions"])
    return np.linalg.solve(F + eps * np.eye(S * A), y)


def run_mdnpg(models, W, T, eta, beta, B, b, kind, eps, seed, bug="none"):
    """Algorithm 1 with REINFORCE estimators; returns the mdnpg-audit-1 dictionary (without
    "models", which the caller fills with the paths)."""
    assert bug in BUGS, bug
    rng = np.random.default_rng(seed)
    n, S, A = len(models), models[0].S, models[0].A
    d = S * A
    W = np.asarray(W, dtype=float)
    b_used = 0.0 if bug == "baseline-ignored" else b
    fixed = bug == "off-policy-actions"
    theta = np.zeros((n, d))
    taus = [[sample_trajectory(models[i], policy(theta[i], S, A), rng, fixed) for _ in range(B)] for i in range(n)]
    if bug == "impossible-transition":
        m0, tau = models[0], taus[0][0]
        s, a = tau["states"][0], tau["actions"][0]
        zero = [t for t in range(S) if m0.P[s, a, t] == 0.0]
        if zero:
            tau["states"][1] = zero[0]
    v = np.array([np.mean([reinforce(models[i], tau, theta[i], b_used) for tau in taus[i]], axis=0) for i in range(n)])
    y = W @ v
    theta_prev = theta.copy()
    iterations = []
    for t in range(T + 1):
        fisher_theta = theta_prev if bug == "fisher-stale" else theta
        dirs = np.array([precondition(kind, eps, models[i], fisher_theta[i], y[i], taus[i][0]) for i in range(n)])
        iterations.append({"t": t, "theta": theta.tolist(), "v": v.tolist(), "y": y.tolist(), "d": dirs.tolist(),
                           "trajectories": taus})
        theta_next = W @ theta + eta * dirs if bug == "mix-after-step" else W @ (theta + eta * dirs)
        if t == T:
            break
        taus = [[sample_trajectory(models[i], policy(theta_next[i], S, A), rng, fixed)] for i in range(n)]
        v_next = np.zeros((n, d))
        for i in range(n):
            tau = taus[i][0]
            g_new = reinforce(models[i], tau, theta_next[i], b_used)
            g_old = reinforce(models[i], tau, theta[i], b_used)
            w = 1.0 if bug == "no-importance-weight" else importance_weight(models[i], tau, theta[i], theta_next[i])
            bb = 1.0 - beta if bug == "momentum-swapped" else beta
            v_next[i] = bb * g_new + (1.0 - bb) * (v[i] + g_new - w * g_old)
        y = W @ (y + v_next) if bug == "no-tracking-correction" else W @ (y + v_next - v)
        theta_prev, theta, v = theta, theta_next, v_next
    return {"format": "mdnpg-audit-1", "W": W.tolist(), "step_size": eta, "momentum": beta, "batch": B,
            "baseline": b, "preconditioner": {"kind": kind, "damping": eps}, "iterations": iterations}


def global_objective(models, x):
    """V(x) = (1/n) sum_i V_i(x) and its gradient (eq. marl1)."""
    vals = [value_and_gradient(m, x) for m in models]
    return np.mean([v for v, _ in vals]), np.mean([g for _, g in vals], axis=0)


def consensus(X):
    return float(((X - X.mean(axis=0)) ** 2).sum())


def run_exact_gt(models, W, T, eta):
    """Exact gradient tracking (H = I, v_i^t = grad V_i(theta_i^t)): the records of
    `mdnpg run --algorithm exact-gt` (NOTATION.md, Records)."""
    n, d = len(models), models[0].S * models[0].A
    W = np.asarray(W, dtype=float)
    theta = np.zeros((n, d))
    v = np.array([value_and_gradient(models[i], theta[i])[1] for i in range(n)])
    y = W @ v
    records = []
    for t in range(T + 1):
        D = y.copy()
        theta_next = W @ (theta + eta * D)
        bar = theta.mean(axis=0)
        val, g_bar = global_objective(models, bar)
        G = np.array([global_objective(models, theta[i])[1] for i in range(n)])
        records.append({"t": t, "value_at_mean": float(val), "grad_norm2_at_mean": float(g_bar @ g_bar),
                        "grad_norm2_avg": float(np.mean((G ** 2).sum(axis=1))), "consensus_error": consensus(theta),
                        "tracking_error": consensus(y), "direction_norm2": float((D ** 2).sum()),
                        "step_norm2": float(((theta_next - theta) ** 2).sum()),
                        "estimator_error": 0.0})
        if t == T:
            break
        v_next = np.array([value_and_gradient(models[i], theta_next[i])[1] for i in range(n)])
        y = W @ (y + v_next - v)
        theta, v = theta_next, v_next
    return records


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["trace", "exact-gt"])
    ap.add_argument("out")
    ap.add_argument("models", nargs="+")
    ap.add_argument("--W", required=True, help="{\"W\": n x n}")
    ap.add_argument("--bug", default="none", choices=sorted(BUGS))
    ap.add_argument("--iterations", type=int, default=6)
    ap.add_argument("--step-size", type=float, default=0.1)
    ap.add_argument("--momentum", type=float, default=0.5)
    ap.add_argument("--batch", type=int, default=3)
    ap.add_argument("--baseline", type=float, default=0.25)
    ap.add_argument("--preconditioner", default="damped", choices=["damped", "identity", "sampled-damped"])
    ap.add_argument("--damping", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    with open(a.W) as f:
        W = json.load(f)["W"]
    models = [Model(p) for p in a.models]
    if a.what == "exact-gt":
        out = {"records": run_exact_gt(models, W, a.iterations, a.step_size)}
    else:
        out = run_mdnpg(models, W, a.iterations, a.step_size, a.momentum, a.batch, a.baseline, a.preconditioner,
                        a.damping, a.seed, a.bug)
        base = os.path.dirname(os.path.abspath(a.out))
        out["models"] = [os.path.relpath(os.path.abspath(p), base) for p in a.models]
    with open(a.out, "w") as f:
        json.dump(out, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
