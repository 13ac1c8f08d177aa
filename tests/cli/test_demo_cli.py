"""CLI test of `mdnpg demo`: every topic at its smallest (default) size, and its printed numbers
checked against what they claim to show, recomputed here independently (from `mdnpg graph --json`
for rho, and from the raw data the demo writes: figure JSON files, tracking states, matrices).
Also: the topic list, unknown topic (exit 2, topics listed), bad options (exit 2, nothing written),
and determinism in --seed.
"""
import json
import math
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import check, finish, run  # noqa: E402

EPS = sys.float_info.epsilon
TOPICS = ["consensus", "tracking", "variance-reduction", "natural-gradient", "fisher-blocks", "rate",
          "theory-vs-practice"]
VALUE = re.compile(r"^value: (.+?) = (\S+)$")
TMP = tempfile.mkdtemp(prefix="mdnpg-demo-test-")


def values_of(stdout):
    out = {}
    for line in stdout.splitlines():
        m = VALUE.match(line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


def demo(topic, *extra, sub=None):
    d = os.path.join(TMP, sub or topic)
    rc, out, err = run("demo", topic, "--out", d, *extra)
    return rc, out, err, values_of(out), d


def load(d, name):
    with open(os.path.join(d, name)) as f:
        return json.load(f)


def series(fig, name):
    for s in fig["series"]:
        if s["name"] == name:
            return s
    raise KeyError(name)


def check_figure_format(name, fig):
    ok = fig.get("kind") == "figure" and all(k in fig for k in ("id", "title", "x_label", "y_label", "log_x", "log_y",
                                                                "series", "notes"))
    for s in fig.get("series", []):
        ok = ok and len(s["x"]) == len(s["mean"]) == len(s["lo"]) == len(s["hi"])
    check(f"{name}: pinned figure format", ok, str(list(fig.keys())))


def close(a, b, rel=1e-12, abs_=0.0):
    return abs(a - b) <= abs_ + rel * max(abs(a), abs(b))


def exact_garnet(seed, states, actions, horizon, theta, tag):
    """`mdnpg exact --json` on the demo's Garnet at theta (written to a file here)."""
    path = os.path.join(TMP, f"theta-{tag}.json")
    with open(path, "w") as f:
        json.dump({"theta": theta}, f)
    rc, out, err = run("exact", "--env", "garnet", "--seed", str(seed), "--states", str(states), "--actions", str(actions),
                       "--branching", "2", "--horizon", str(horizon), "--gamma", "0.9", "--theta", path, "--json")
    return json.loads(out) if rc == 0 else None


def integer_value(stdout, name):
    m = re.search(rf"^value: {re.escape(name)} = (\d+)$", stdout, re.M)
    return int(m.group(1)) if m else None


def graph_rho(topology, n):
    rc, out, _ = run("graph", "--topology", topology, "--agents", str(n), "--weights", "metropolis", "--json")
    return json.loads(out)["rho"] if rc == 0 else float("nan")


# --- the topic list, unknown topic, bad options --------------------------------------------------
rc, out, _ = run("demo")
check("demo lists topics", rc == 0 and all(re.search(rf"^  {t} ", out, re.M) for t in TOPICS), out)
rc, out, err, _, d = demo("no-such-topic")
check("unknown topic exits 2 listing the topics", rc == 2 and all(t in err for t in TOPICS) and not os.path.exists(d), err)
for args, why in ((["consensus", "--agents", "3"], "agents out of range"),
                  (["variance-reduction", "--agents", "3"], "option not used by the topic"),
                  (["consensus", "--topology", "ring"], "option not used by the topic"),
                  (["tracking", "--topology", "no-such-graph"], "unknown topology"),
                  (["consensus", "--seed", "-3"], "negative seed"),
                  (["consensus", "--no-such-option"], "unknown option")):
    d = os.path.join(TMP, "bad-" + str(abs(hash(tuple(args)))))
    rc, out, err = run("demo", *args, "--out", d)
    check(f"bad options ({why}) exit 2, nothing written", rc == 2 and not os.path.exists(d), f"rc={rc} {err}")

# --- determinism -------------------------------------------------------------------------------
a = demo("variance-reduction", "--seed", "7", sub="det")
a_files = {n: open(os.path.join(a[4], n), "rb").read() for n in sorted(os.listdir(a[4]))}
b = demo("variance-reduction", "--seed", "7", sub="det")
b_files = {n: open(os.path.join(b[4], n), "rb").read() for n in sorted(os.listdir(b[4]))}
check("same seed: identical output and files (figures included)", a[0] == 0 and a[1] == b[1] and a_files == b_files)
# Every figure / heat map file is rendered beside its data: SVG, PNG (signature) and PDF.
for n, body in a_files.items():
    doc = json.loads(body) if n.endswith(".json") else None
    if isinstance(doc, dict) and doc.get("kind") in ("figure", "heatmap"):
        stem = os.path.join(a[4], n[:-5])
        ok = all(os.path.exists(stem + e) for e in (".svg", ".png", ".pdf", ".gp", ".dat"))
        check(f"figure {n} rendered (svg, png, pdf, with its .gp and .dat)",
              ok and open(stem + ".png", "rb").read(8) == b"\x89PNG\r\n\x1a\n" and b"<svg" in open(stem + ".svg", "rb").read(),
              str(sorted(os.listdir(a[4]))))
c = demo("variance-reduction", "--seed", "8", sub="det8")
check("another seed: other numbers", c[0] == 0 and c[3] != a[3])

# --- 1. consensus --------------------------------------------------------------------------------
rc, out, err, v, d = demo("consensus")
check("consensus runs", rc == 0, err)
if rc == 0:
    fig = load(d, "consensus.json")
    check_figure_format("consensus", fig)
    n, dim = int(v["agents"]), int(v["dim"])
    for g in ("ring", "complete", "bipartite"):
        # Both are dense spectral computations of the same W: they agree to a few n u.
        check(f"consensus: rho[{g}] = mdnpg graph's rho", close(v[f"rho[{g}]"], graph_rho(g, n), 0, 100 * n * EPS),
              f"{v[f'rho[{g}]']} vs {graph_rho(g, n)}")
    for g in ("identity", "permutation"):
        check(f"consensus: rho[{g}] = 1", close(v[f"rho[{g}]"], 1.0, 0, 100 * n * EPS), str(v[f"rho[{g}]"]))
    for g in ("ring", "complete", "bipartite", "identity", "permutation"):
        err_s, bnd_s = series(fig, f"{g}: error"), series(fig, f"{g}: rho^t bound")
        e0, rho, m = err_s["mean"][0], v[f"rho[{g}]"], v[f"max_abs_theta0[{g}]"]
        # Rounding of t products W X: each adds at most n u max|X| per entry (max|X^t| <= max|X^0|
        # for a nonnegative doubly stochastic W), i.e. n u sqrt(n d) max|X^0| in Frobenius norm.
        ok = all(e <= rho ** t * e0 + (t + 1) * n * EPS * math.sqrt(n * dim) * m + 1e-300
                 for t, e in zip(err_s["x"], err_s["mean"]))
        check(f"consensus[{g}]: error <= rho^t error_0 at every t", ok)
        check(f"consensus[{g}]: bound series = rho^t error_0",
              all(close(b, rho ** t * e0, 1e-12) for t, b in zip(bnd_s["x"], bnd_s["mean"])))
        check(f"consensus[{g}]: printed error_T = figure", v[f"error_T[{g}]"] == err_s["mean"][-1] and
              v[f"error_0[{g}]"] == e0)
    check("consensus: degenerate W do not mix", v["error_T[identity]"] == v["error_0[identity]"] and
          close(v["error_T[permutation]"], v["error_0[permutation]"], 1e-12))

# --- 2. tracking ---------------------------------------------------------------------------------
rc, out, err, v, d = demo("tracking")
check("tracking runs", rc == 0, err)
if rc == 0:
    check_figure_format("tracking", load(d, "tracking.json"))
    states = load(d, "tracking_states.json")
    res, spread = 0.0, 0.0
    for st in states:
        n, dd = len(st["y"]), len(st["y"][0])
        ybar = [sum(st["y"][i][k] for i in range(n)) / n for k in range(dd)]
        vbar = [sum(st["v"][i][k] for i in range(n)) / n for k in range(dd)]
        res = max(res, max(abs(ybar[k] - vbar[k]) for k in range(dd)))
        spread = max(spread, max(math.sqrt(sum((st["y"][i][k] - ybar[k]) ** 2 for k in range(dd))) for i in range(n)))
    tol = v["tracker_residual_tolerance"]
    check("tracking: recomputed max |ybar - vbar| <= tolerance", res <= tol, f"{res} > {tol}")
    # The demo's and our means are sums in different orders: they differ by a few u of the scale.
    check("tracking: printed residual = recomputed", abs(res - v["max_tracker_residual"]) <= tol, f"{res} {v['max_tracker_residual']}")
    check("tracking: the record's residual agrees", v["max_tracker_residual_record"] <= tol)
    check("tracking: printed spread = recomputed", close(spread, v["max_tracker_spread"], 1e-9))
    check("tracking: trackers differ (spread far above rounding)", spread > 1e6 * tol, f"{spread} vs {tol}")

# --- 3. variance-reduction -----------------------------------------------------------------------
rc, out, err, v, d = demo("variance-reduction")
check("variance-reduction runs", rc == 0, err)
if rc == 0:
    fe, fb = load(d, "variance_reduction_error.json"), load(d, "variance_reduction_bias.json")
    check_figure_format("variance-reduction error", fe)
    check_figure_format("variance-reduction bias", fb)
    # 5 standard errors: a deterministic seed, and a 5-sigma miss has probability < 1e-6.
    se = v["reinforce_mse_T_standard_error"]
    check("variance-reduction: REINFORCE Monte Carlo MSE = exact Var within 5 SE",
          abs(v["reinforce_mse_T"] - v["reinforce_exact_variance_T"]) <= 5 * se,
          f"{v['reinforce_mse_T']} vs {v['reinforce_exact_variance_T']} (SE {se})")
    ex = series(fe, "exact Var of REINFORCE")["mean"]
    check("variance-reduction: exact Var in figure = printed", ex[-1] == v["reinforce_exact_variance_T"])
    path = load(d, "variance_reduction_path.json")
    gs = integer_value(out, "garnet_seed")
    S, A = len(path[0]["theta"]), len(path[0]["theta"][0])
    for t in (0, len(path) - 1):
        e = exact_garnet(gs, S, A, 6, path[t]["theta"], f"vr{t}")
        # The same moment DP on the same model and theta (the JSON round trip of doubles is exact).
        check(f"variance-reduction: exact Var at t = {t} = mdnpg exact's", e is not None and
              close(e["reinforce_variance"], ex[t], 1e-12), f"{e and e['reinforce_variance']} vs {ex[t]}")
    rf = series(fe, "REINFORCE (beta = 1)")["mean"]
    T = len(rf) - 1
    late = sum(rf[T // 2:]) / (T - T // 2 + 1)
    check("variance-reduction: printed late MSE (beta = 1) = figure", close(late, v["mse_late[beta=1]"], 1e-12))
    # With omega the estimator is unbiased: ||mean - grad|| is Monte Carlo noise of size at most
    # sqrt(MSE/K), so the ratio stays O(1); 4 leaves room for the max over t of ~20 such ratios.
    check("variance-reduction: with the weight, no bias beyond noise", v["bias_ratio_with_weight"] <= 4.0,
          str(v["bias_ratio_with_weight"]))
    without = [s for s in fb["series"] if "without" in s["name"]][0]["mean"]
    check("variance-reduction: printed bias ratio (without weight) = figure",
          close(max(without), v["bias_ratio_without_weight"], 1e-12))
    check("variance-reduction: without the weight the bias shows", v["bias_ratio_without_weight"] > 4.0,
          str(v["bias_ratio_without_weight"]))

# --- 4. natural-gradient -------------------------------------------------------------------------
rc, out, err, v, d = demo("natural-gradient")
check("natural-gradient runs", rc == 0, err)
if rc == 0:
    fv, fm = load(d, "natural_gradient_value.json"), load(d, "natural_gradient_fisher.json")
    check_figure_format("natural-gradient", fv)
    check("natural-gradient: V(theta^0) the same for all methods", len({s["mean"][0] for s in fv["series"]}) == 1 and
          fv["series"][0]["mean"][0] == v["value_0"])
    for name in ("PG", "NPG damped", "NPG pinv"):
        check(f"natural-gradient: printed V_T[{name}] = figure", series(fv, name)["mean"][-1] == v[f"value_T[{name}]"])
    check("natural-gradient: NPG leaves the plateau faster than PG", v["value_T[NPG pinv]"] > v["value_T[PG]"] and
          v["value_T[NPG damped]"] > v["value_T[PG]"])
    F, R = fm["matrix"], fm["rows"]
    check("natural-gradient: Fisher matrix format", fm["kind"] == "heatmap" and R == fm["cols"] == len(F))
    A = R // 5  # S = 5 states (index s*A + a)
    fmax = max(abs(x) for row in F for x in row)
    check("natural-gradient: Fisher symmetric", all(abs(F[i][j] - F[j][i]) <= 4 * EPS * fmax for i in range(R) for j in range(R)))
    check("natural-gradient: zero outside the per-state blocks",
          all(F[i][j] == 0 for i in range(R) for j in range(R) if i // A != j // A))
    # (diag p - p p^T) 1 = 0: each row sums to zero up to A rounding errors of the largest entry.
    check("natural-gradient: rows of each block sum to 0 (softmax shift)", all(abs(sum(row)) <= 4 * A * EPS * fmax for row in F))
    check("natural-gradient: one zero eigenvalue per state", v["fisher_zero_eigenvalues"] == R // A)
    th0 = load(d, "natural_gradient_theta0.json")["theta"]
    e = exact_garnet(integer_value(out, "garnet_seed"), len(th0), len(th0[0]), 8, th0, "ng")
    check("natural-gradient: V(theta^0) = mdnpg exact's", e is not None and close(e["value"], v["value_0"], 1e-12))
    if e is not None:
        g2 = sum(x * x for row in e["gradient"] for x in row)
        check("natural-gradient: ||grad V(theta^0)||^2 = mdnpg exact's", close(g2, v["grad_norm2_0"], 1e-10), f"{g2} {v['grad_norm2_0']}")
        Fe = e["fisher"]
        check("natural-gradient: Fisher figure = mdnpg exact's Fisher",
              all(abs(Fe[i][j] - F[i][j]) <= 4 * EPS * fmax for i in range(R) for j in range(R)))

# --- 5. fisher-blocks ----------------------------------------------------------------------------
rc, out, err, v, d = demo("fisher-blocks")
check("fisher-blocks runs", rc == 0, err)
if rc == 0:
    fm = load(d, "fisher_blocks_product.json")
    F, R, b = fm["matrix"], fm["rows"], int(v["agent_block_size"])
    off = max(abs(F[i][j]) for i in range(R) for j in range(R) if i // b != j // b)
    on = max(abs(F[i][j]) for i in range(R) for j in range(R) if i // b == j // b)
    check("fisher-blocks: printed off-block max = recomputed", off == v["max_off_block"] and on == v["max_in_block"])
    check("fisher-blocks: off-block entries within the rounding bound (Lemma FIM)", off <= v["off_block_tolerance"],
          f"{off} > {v['off_block_tolerance']}")
    check("fisher-blocks: in-block entries far from zero", on > 1e6 * v["off_block_tolerance"])
    jm = load(d, "fisher_blocks_joint_state0.json")
    J = jm["matrix"]
    jmax = max(abs(J[i][k]) for i in range(jm["rows"]) for k in range(jm["cols"]) if i != k)
    check("fisher-blocks: joint softmax couples its actions", jmax == v["joint_state0_max_offdiagonal"] and
          jmax > 1e6 * v["off_block_tolerance"])

# --- 6. rate -------------------------------------------------------------------------------------
rc, out, err, v, d = demo("rate")
check("rate runs", rc == 0, err)
if rc == 0:
    fig = load(d, "rate.json")
    check_figure_format("rate", fig)
    s = fig["series"][0]
    lx, ly = [math.log(x) for x in s["x"]], [math.log(y) for y in s["mean"]]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
    check("rate: printed slope = least squares on the figure data", close(slope, v["slope"], 1e-10), f"{slope} {v['slope']}")
    check("rate: band contains the mean", all(lo <= m <= hi for lo, m, hi in zip(s["lo"], s["mean"], s["hi"])))

# --- 7. theory-vs-practice -----------------------------------------------------------------------
rc, out, err, v, d = demo("theory-vs-practice")
check("theory-vs-practice runs", rc == 0, err)
if rc == 0:
    fig = load(d, "theory_vs_practice.json")
    check_figure_format("theory-vs-practice", fig)
    g = fig["series"][0]["mean"]
    check("theory-vs-practice: observed = mean of the figure", close(sum(g) / len(g), v["observed"], 1e-12))
    check("theory-vs-practice: looseness = bound / observed", close(v["bound_path"] / v["observed"], v["looseness_path"], 1e-12))
    check("theory-vs-practice: rho = mdnpg graph's", close(v["rho"], graph_rho("ring", 4), 0, 400 * EPS))
    check("theory-vs-practice: the bound holds on this run", v["bound_path"] >= v["observed"])
    check("theory-vs-practice: eta_max_path < eta (the practical step violates the condition)", v["eta_max_path"] < v["eta"])

finish()
