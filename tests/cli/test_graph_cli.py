#!/usr/bin/env python3
"""Command-line tests of `mdnpg graph` (pinned interface, README.md).

Run by ctest as:  python3 test_graph_cli.py <path-to-mdnpg> <reference-data-dir>
Python standard library only. Every rho is checked against an independent computation written
here (cyclic Jacobi on (W - J/n)^T (W - J/n), W read back from the program's own JSON or built
here), on matrices the program has never seen (seeded, generated in this file). Prints
"N passed, M failed" last and exits non-zero on any failure.
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

U = 2.0 ** -53  # unit roundoff of double

PASSED = 0
FAILED = 0


def check(name, cond, detail=""):
    global PASSED, FAILED
    if cond:
        PASSED += 1
    else:
        FAILED += 1
        print("FAIL: %s %s" % (name, detail))


def run(args, expect=None):
    p = subprocess.run([MDNPG, "graph"] + args, capture_output=True, text=True, timeout=300)
    if expect is not None and p.returncode != expect:
        print("  command: graph %s\n  rc=%d\n  stderr: %s" % (" ".join(args), p.returncode, p.stderr.strip()[:500]))
    return p


def run_json(args, name):
    p = run(args + ["--json"], expect=0)
    check(name + ": exit 0", p.returncode == 0, p.stderr)
    if p.returncode != 0:
        return None
    try:
        return json.loads(p.stdout)
    except ValueError as e:
        check(name + ": one JSON object on stdout", False, str(e))
        return None


TMP = tempfile.mkdtemp(prefix="graph_cli_")


def write_json(name, doc):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        json.dump(doc, f)  # repr floats: round-trip exact
    return path


def write_text(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


# ---------------------------------------------------------------------------------------------
# Independent linear algebra (no numpy).

def jacobi_eigenvalues(a):
    """Eigenvalues of a symmetric matrix by the cyclic Jacobi method (backward stable: the
    result is exact for a + E with ||E||_F of a few n u ||a||_F)."""
    n = len(a)
    a = [row[:] for row in a]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        scale = sum(a[i][j] ** 2 for i in range(n) for j in range(n))
        if off <= (U * U) * scale * 1e-4 or off == 0.0:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if a[p][q] == 0.0:
                    continue
                theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(n):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return [a[i][i] for i in range(n)]


def centred(w):
    n = len(w)
    return [[w[i][j] - 1.0 / n for j in range(n)] for i in range(n)]


def rho_reference(w):
    """(||W - J/n||_2, its error bound): sqrt of the top eigenvalue of M = B^T B by Jacobi.
    Jacobi's error on M is <= delta = 8 n u ||M||_F (backward stable, plus forming M: n u |B|^2
    per entry); |sqrt(l1) - sqrt(l2)| <= |l1 - l2| / (sqrt(l1) + sqrt(l2)) <= min(sqrt(delta), delta / rho)."""
    b = centred(w)
    n = len(b)
    m = [[sum(b[k][i] * b[k][j] for k in range(n)) for j in range(n)] for i in range(n)]
    lam = max(jacobi_eigenvalues(m))
    rho = math.sqrt(max(lam, 0.0))
    fro = math.sqrt(sum(x * x for row in m for x in row))
    delta = 8 * n * U * max(fro, U)
    return rho, min(math.sqrt(delta), delta / rho if rho > 0 else math.inf)


def close(name, got, want, tol):
    check(name, abs(got - want) <= tol, "got %.17g want %.17g (|diff| %.3g > tol %.3g)" % (got, want, abs(got - want), tol))


def dense_bound(doc):
    e = doc["solver"]["rho"].get("error_bound")
    return e if e is not None else 0.0


def check_rho_independent(name, doc, w=None):
    """rho of the printed (or given) W against the independent computation. The program's dense
    bound plus Jacobi's bound cover the two computations of the same number."""
    if doc is None:
        return
    w = w if w is not None else doc["W"]
    want, tol = rho_reference(w)
    close(name + ": rho vs independent Jacobi", doc["rho"], want, tol + dense_bound(doc))


# Flag definitions, decided here with a threshold that cannot be ambiguous for the generated
# matrices: sums of <= 12 rounded entries are within 12 u ~ 1.3e-15 of an exact 1, and every
# generated non-stochastic row or column is off by >= 1/16; 1e-9 separates the two by six orders.
SEP = 1e-9


def flags_reference(w):
    n = len(w)
    sums = [sum(r) for r in w] + [sum(w[i][j] for i in range(n)) for j in range(n)]
    ambiguous = [x for x in sums if 1e-12 < abs(x - 1) < 1e-6]
    check("generated case is unambiguous (no sum within (1e-12, 1e-6) of 1)", not ambiguous, str(ambiguous))
    rows = all(abs(sum(r) - 1) <= SEP for r in w)
    cols = all(abs(sum(w[i][j] for i in range(n)) - 1) <= SEP for j in range(n))
    sym = all(abs(w[i][j] - w[j][i]) <= SEP * max(abs(w[i][j]), abs(w[j][i]), 1e-300) or w[i][j] == w[j][i]
              for i in range(n) for j in range(n))
    # connected: BFS on the undirected support
    seen, stack = {0}, [0]
    while stack:
        v = stack.pop()
        for u in range(n):
            if u not in seen and (w[v][u] != 0 or w[u][v] != 0):
                seen.add(u)
                stack.append(u)
    nonneg = all(x >= 0 for r in w for x in r)
    return {"row_stochastic": rows, "column_stochastic": cols, "doubly_stochastic": rows and cols,
            "symmetric": sym, "connected": len(seen) == n, "nonnegative": nonneg}


def check_flags(name, doc, w):
    if doc is None:
        return
    for k, v in flags_reference(w).items():
        check("%s: %s = %s" % (name, k, v), doc[k] is v, "got %r" % doc[k])


# ---------------------------------------------------------------------------------------------
# Matrices built here (never by the program).

def permutation_mixture(rng, n, terms):
    w = [[0.0] * n for _ in range(n)]
    weights = [rng.randint(1, 4) for _ in range(terms)]
    total = sum(weights)
    for t in range(terms):
        p = list(range(n))
        rng.shuffle(p)
        for i in range(n):
            w[i][p[i]] += weights[t] / total
    return w


def metropolis(n, edges):
    deg = [0] * n
    for i, j in edges:
        deg[i] += 1
        deg[j] += 1
    w = [[0.0] * n for _ in range(n)]
    for i, j in edges:
        w[i][j] = w[j][i] = 1.0 / (1 + max(deg[i], deg[j]))
    for i in range(n):
        w[i][i] = 1.0 - sum(w[i][j] for j in range(n) if j != i)
    return w


def random_connected_edges(rng, n, extra):
    e = set()
    for i in range(1, n):
        e.add((rng.randrange(i), i))
    for _ in range(extra):
        i, j = rng.randrange(n), rng.randrange(n)
        if i != j:
            e.add((min(i, j), max(i, j)))
    return sorted(e)


# ---------------------------------------------------------------------------------------------

def test_help():
    p = run(["--help"], expect=0)
    check("help: exit 0", p.returncode == 0)
    check("help: lists --topology and --matrix", "--topology" in p.stdout and "--matrix" in p.stdout, p.stdout[:200])


def test_pinned_topologies():
    # The pinned names and schemes; W checked against its construction here, rho independently.
    for topo in ["ring", "complete", "star", "path", "bipartite"]:
        for scheme in ["metropolis", "uniform"]:
            name = "%s/%s" % (topo, scheme)
            doc = run_json(["--topology", topo, "--agents", "6", "--weights", scheme], name)
            if doc is None:
                continue
            for k in ["W", "rho", "row_stochastic", "column_stochastic", "doubly_stochastic", "symmetric", "connected"]:
                check(name + ": key " + k, k in doc)
            w = doc["W"]
            check(name + ": W is 6 x 6", len(w) == 6 and all(len(r) == 6 for r in w))
            check_rho_independent(name, doc)
            check_flags(name, doc, w)
            if scheme == "uniform":
                # 1/(deg+1) on each closed neighbourhood, exactly.
                ok = all(all(x == 0 or x == 1.0 / (sum(1 for y in r if y != 0)) for x in r) for r in w)
                check(name + ": uniform weights are 1/(deg+1)", ok, str(w))


def test_closed_forms():
    cases = [
        (["--topology", "ring", "--agents", "7", "--weights", "uniform"], 1 / 3 + 2 / 3 * math.cos(2 * math.pi / 7)),
        (["--topology", "ring", "--agents", "12", "--weights", "uniform"], 1 / 3 + 2 / 3 * math.cos(2 * math.pi / 12)),
        (["--topology", "complete", "--agents", "6", "--weights", "metropolis"], 0.0),
        (["--topology", "star", "--agents", "6", "--weights", "metropolis"], 1 - 1 / 6),
        (["--topology", "path", "--agents", "6", "--weights", "max-degree"], (1 + 2 * math.cos(math.pi / 6)) / 3),
        (["--topology", "hypercube", "--agents", "16", "--weights", "max-degree"], 3 / 5),
        (["--topology", "complete", "--agents", "6", "--weights", "lazy-metropolis"], 0.5),
    ]
    for args, want in cases:
        name = "closed form " + " ".join(args[1::2])
        doc = run_json(args, name)
        if doc is None:
            continue
        # The program's dense bound, plus the stored W's distance from the exact one (each of the
        # k <= 6 entries of a row within k u, ||dW||_2 <= k^2 u) and the closed form's 4 u.
        close(name, doc["rho"], want, dense_bound(doc) + 40 * U)


def test_paper_files():
    want = {"dense": 0.0, "ring": 1 / 3 + 2 / 3 * math.cos(2 * math.pi / 5), "bipartite": 0.5}
    topo = {"dense": "paper-dense", "ring": "paper-ring", "bipartite": "paper-bipartite"}
    for which, rho in want.items():
        path = os.path.join(REF, "connectivity_n5_%s.json" % which)
        with open(path) as f:
            pi = json.load(f)["pi"]
        for opt in ["--connectivity", "--matrix"]:
            name = "paper %s via %s" % (which, opt)
            doc = run_json([opt, path], name)
            if doc is None:
                continue
            close(name + ": rho", doc["rho"], rho, dense_bound(doc) + 8 * U)
            check(name + ": W = pi", doc["W"] == pi)
            check(name + ": doubly stochastic, symmetric, connected",
                  doc["doubly_stochastic"] and doc["symmetric"] and doc["connected"])
            check(name + ": support inside the file's connectivity", doc["support_in_graph"] is True)
        doc = run_json(["--topology", topo[which]], "topology " + topo[which])
        if doc is not None:
            check("topology %s reproduces the released W exactly" % topo[which], doc["W"] == pi, str(doc["W"]))
    # The plain names with the paper's scheme (the README's description of the released code).
    with open(os.path.join(REF, "connectivity_n5_bipartite.json")) as f:
        bip = json.load(f)["pi"]
    doc = run_json(["--topology", "bipartite", "--agents", "5", "--weights", "paper"], "bipartite --weights paper")
    if doc is not None:
        check("bipartite with the paper's scheme = released W", doc["W"] == bip, str(doc["W"]))
    with open(os.path.join(REF, "connectivity_n5_ring.json")) as f:
        ring = json.load(f)["pi"]
    doc = run_json(["--topology", "ring", "--agents", "5", "--weights", "uniform"], "ring uniform")
    if doc is not None:
        check("ring uniform = released (I + A)/3", doc["W"] == ring)
    p = run(["--topology", "paper-ring", "--weights", "metropolis"], expect=2)
    check("paper-ring with another scheme: exit 2", p.returncode == 2, p.stderr)


def test_unseen_matrices():
    rng = random.Random(20240917)
    mats = []
    for k in range(6):
        n = rng.randint(3, 10)
        mats.append(("permutation mixture %d (n=%d)" % (k, n), permutation_mixture(rng, n, rng.randint(2, 4))))
    for k in range(3):
        n = rng.randint(3, 10)
        mats.append(("metropolis built here %d (n=%d)" % (k, n), metropolis(n, random_connected_edges(rng, n, n))))
    for k in range(3):
        n = rng.randint(3, 9)
        w = [[rng.randint(0, 4) / 4 for _ in range(n)] for _ in range(n)]
        for i in range(n):
            w[i][(i + 1) % n] += 0.5  # keeps the support connected and every row non-zero
            s = sum(w[i])
            w[i] = [x / s for x in w[i]]
        mats.append(("row-normalised %d (n=%d)" % (k, n), w))
    for k in range(2):
        n = rng.randint(3, 8)
        w = [[rng.randint(0, 8) / 16 for _ in range(n)] for _ in range(n)]
        for i in range(n):
            w[i][(i + 1) % n] += 1 / 16  # connected support; sums are exact multiples of 1/16
        mats.append(("weights k/16 %d (n=%d)" % (k, n), w))
    for name, w in mats:
        path = write_json("unseen_%d.json" % len(PATHS), {"W": w})
        PATHS.append(path)
        doc = run_json(["--matrix", path], name)
        check_rho_independent(name, doc, w)
        check_flags(name, doc, w)
        if doc is not None:
            check(name + ": W echoed exactly", doc["W"] == w)
            # ||B|| >= spectral radius of B, always; for the non-symmetric doubly stochastic
            # mixtures the gap is large.
            sr = doc["spectral_radius"]
            check(name + ": rho >= spectral radius", doc["rho"] >= sr - dense_bound(doc), "%r < %r" % (doc["rho"], sr))
    # A signed W (needs --allow-negative): I - L/2 on a star of 4 (centre keeps 1 - 3/2).
    w = [[-0.5, 0.5, 0.5, 0.5], [0.5, 0.5, 0, 0], [0.5, 0, 0.5, 0], [0.5, 0, 0, 0.5]]
    path = write_json("signed.json", {"W": w})
    p = run(["--matrix", path, "--json"], expect=2)
    check("signed W rejected by default: exit 2", p.returncode == 2)
    check("signed W: message names file, entry, value, constraint",
          path in p.stderr and "W[0][0]" in p.stderr and "-0.5" in p.stderr and ">= 0" in p.stderr, p.stderr)
    doc = run_json(["--matrix", path, "--allow-negative"], "signed W allowed")
    check_rho_independent("signed W", doc, w)
    check_flags("signed W", doc, w)


def test_degenerate_and_nonsymmetric():
    # de Bruijn-type: doubly stochastic, primitive, W^2 = J/4: rho = 1, spectral radius 0.
    w = [[0.5, 0.5, 0, 0], [0, 0, 0.5, 0.5], [0.5, 0.5, 0, 0], [0, 0, 0.5, 0.5]]
    doc = run_json(["--matrix", write_json("debruijn.json", {"W": w})], "de Bruijn")
    if doc is not None:
        check_rho_independent("de Bruijn", doc, w)
        check("de Bruijn: doubly stochastic, not symmetric", doc["doubly_stochastic"] and not doc["symmetric"])
        # Nilpotent B with 2 x 2 Jordan blocks: computed eigenvalues are within sqrt(backward error).
        check("de Bruijn: spectral radius ~ 0", doc["spectral_radius"] <= math.sqrt(dense_bound(doc)), str(doc["spectral_radius"]))
        check("de Bruijn: rho_below_one false", doc["rho_below_one"] is False)
        check("de Bruijn: explained", "W^T W is reducible" in (doc["rho_explanation"] or ""), str(doc["rho_explanation"]))
    # W = I: disconnected, rejected unless asked.
    ident = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    path = write_json("identity.json", {"W": ident})
    p = run(["--matrix", path, "--json"], expect=2)
    check("identity: disconnected rejected, exit 2", p.returncode == 2 and "components" in p.stderr, p.stderr)
    doc = run_json(["--matrix", path, "--allow-disconnected"], "identity allowed")
    if doc is not None:
        check("identity: connected false", doc["connected"] is False)
        close("identity: rho = 1", doc["rho"], 1.0, dense_bound(doc))
        check("identity: says why", "disconnected" in (doc["rho_explanation"] or ""), str(doc["rho_explanation"]))
    # Uniform on a star: row- but not column-stochastic, not symmetric.
    doc = run_json(["--topology", "star", "--agents", "5", "--weights", "uniform"], "star uniform")
    if doc is not None:
        check("star uniform: row yes, column no, doubly no, symmetric no",
              doc["row_stochastic"] and not doc["column_stochastic"] and not doc["doubly_stochastic"] and not doc["symmetric"])
        check("star uniform: contraction within rho (W 1 = 1)", doc["contraction"]["within_rho"] is True)
    # Best constant on a star has a negative centre weight: generated, so analysed, flagged.
    doc = run_json(["--topology", "star", "--agents", "6", "--weights", "best-constant"], "star best-constant")
    if doc is not None:
        check("star best-constant: nonnegative false", doc["nonnegative"] is False)
        # alpha = 2/(l1 + l5) comes from a dense solve of L (||L||_F = sqrt(40)): each eigenvalue
        # within e = 4 * 6 * u * sqrt(40); rho = |1 - alpha l| moves by <= 2 alpha e (1 + alpha l) <= 4 e.
        e = 4 * 6 * U * math.sqrt(40)
        close("star best-constant: rho = (n-1)/(n+1)", doc["rho"], 5 / 7, dense_bound(doc) + 4 * e + 4 * U)
    # Support check against a separate graph.
    kw = [[1 / 6] * 6 for _ in range(6)]
    path = write_json("complete6.json", {"W": kw})
    doc = run_json(["--matrix", path, "--topology", "ring", "--agents", "6"], "complete W on a ring")
    if doc is not None:
        check("complete W on a ring: support_in_graph false", doc["support_in_graph"] is False)
        check("complete W on a ring: entries outside counted", doc["entries_outside_graph"] == 30 - 12)
    doc = run_json(["--matrix", path, "--topology", "complete", "--agents", "6"], "complete W on K6")
    if doc is not None:
        check("complete W on K6: support_in_graph true", doc["support_in_graph"] is True)
    # A non-row-stochastic W whose one-step consensus ratio exceeds rho: W = 2I (rho = 2).
    doc = run_json(["--matrix", write_json("twice.json", {"W": [[2, 0], [0, 2]]}), "--allow-disconnected"], "2I")
    if doc is not None:
        check("2I: contraction exceeds rho", doc["contraction"]["within_rho"] is False)
        check("2I: rho_below_one false, not doubly stochastic", doc["rho_below_one"] is False and not doc["doubly_stochastic"])


def test_engines_agree():
    cases = [
        ["--topology", "ring", "--agents", "300", "--weights", "uniform"],
        ["--topology", "random-geometric", "--agents", "400", "--radius", "0.12", "--connected", "--seed", "3"],
        ["--topology", "star", "--agents", "50", "--weights", "uniform"],  # non-symmetric
        ["--topology", "torus", "--rows", "12", "--cols", "15", "--weights", "lazy-metropolis"],
    ]
    for args in cases:
        name = "engines " + " ".join(args[1::2])
        d = run_json(args + ["--engine", "dense"], name + " dense")
        s = run_json(args + ["--engine", "sparse"], name + " sparse")
        if d is None or s is None:
            continue
        check(name + ": sparse converged", s["solver"]["rho"]["status"] == "converged", s["solver"]["rho"]["status"])
        # Lanczos residual bound (it converged to the top eigenvalue, which this checks) plus the
        # dense bound.
        close(name + ": sparse = dense", s["rho"], d["rho"], s["solver"]["rho"]["error_bound"] + dense_bound(d))
        check(name + ": same W", s["W"] == d["W"])


def test_large_n():
    n = 3000
    doc = run_json(["--topology", "ring", "--agents", str(n), "--weights", "uniform"], "ring 3000")
    if doc is None:
        return
    check("ring 3000: auto picks the circulant engine", doc["engine"] == "circulant", doc["engine"])
    check("ring 3000: W omitted and said so", "W" not in doc and "W_omitted" in doc)
    want = 1 / 3 + 2 / 3 * math.cos(2 * math.pi / n)
    # The circulant engine: its error bound, plus the stored W's distance from (I + A)/3 (3 entries
    # a row, each within u: 3 u) and the closed form's 4 u; 1 - rho = 1.5e-6 is resolved.
    st = doc["solver"]["rho"]
    check("ring 3000 circulant: direct, residual tiny", st["status"] == "direct" and st["residual"] <= 1e-13, "%r" % st)
    close("ring 3000 circulant: rho", doc["rho"], want, st["error_bound"] + 7 * U)
    check("ring 3000 circulant: rho < 1 decided", doc["rho_below_one"] is True and doc["rho_upper"] < 1)
    sparse_doc = run_json(["--topology", "ring", "--agents", str(n), "--weights", "uniform", "--engine", "sparse"],
                          "ring 3000 sparse")
    if sparse_doc is None:
        return
    doc = sparse_doc
    check("ring 3000: --engine sparse is Lanczos", doc["engine"] == "sparse")
    # Negative control: the circulant engine refuses a W that is not circulant.
    p = run(["--topology", "random-geometric", "--agents", "40", "--connected", "--seed", "3", "--weights",
             "metropolis", "--engine", "circulant"], expect=2)
    check("circulant engine on a random graph: exit 2, says why",
          p.returncode == 2 and "not circulant" in p.stderr and p.stdout == "", p.stderr)
    # Certified bracket (||B u||/||u|| below, the norm bound above, each with its own rounding
    # allowed for): only the closed form's rounding (a cos and two flops, 4 u) is added.
    check("ring 3000: bracket contains the closed form",
          doc["rho_lower"] <= want + 4 * U and doc["rho_upper"] >= want - 4 * U, "%r" % doc)
    st = doc["solver"]["rho"]
    check("ring 3000: solver status reported", st["status"] in ("converged", "not-converged") and st["residual"] >= 0)
    if st["status"] == "converged":
        # Residual bound, plus the Rayleigh quotient's rounding (an n-term dot product: n u) and 4 u.
        close("ring 3000: rho (converged)", doc["rho"], want, st["error_bound"] + (n + 4) * U)
    out = os.path.join(TMP, "ring3000.json")
    p = run(["--topology", "ring", "--agents", str(n), "--weights", "uniform", "--engine", "sparse",
             "--max-restarts", "5", "--write", out, "--json"], expect=0)
    check("ring 3000 --write: exit 0", p.returncode == 0)
    if p.returncode == 0:
        with open(out) as f:
            wdoc = json.load(f)
        check("ring 3000 --write: sparse layout", wdoc.get("num_agents") == n and len(wdoc["W_sparse"]) == 3 * n)
        back = run_json(["--matrix", out, "--engine", "sparse", "--max-restarts", "5"], "ring 3000 read back")
        if back is not None:
            check("ring 3000 read back: same flags", all(back[k] == json.loads(p.stdout)[k] for k in
                                                        ["doubly_stochastic", "symmetric", "connected", "nnz"]))


def test_errors():
    cases = []
    cases.append(("non-square", write_json("nonsquare.json", {"W": [[1, 0, 0], [0, 1, 0]]}), ["W", "2 x 3", "square"]))
    cases.append(("ragged", write_json("ragged.json", {"W": [[1, 0], [0]]}), ["W[1]", "entries"]))
    cases.append(("NaN token", write_text("nan.json", '{"W": [[NaN, 0], [0, 1]]}'), ["NaN", "valid JSON"]))
    cases.append(("overflow", write_text("inf.json", '{"W": [[1e999, 0], [0, 1]]}'), ["finite"]))
    cases.append(("null entry", write_text("null.json", '{"W": [[1, 0], [null, 1]]}'), ["W[1][0]", "null", "finite"]))
    cases.append(("negative", write_json("neg.json", {"W": [[0.5, 0.5], [1.5, -0.5]]}), ["W[1][1]", "-0.5", ">= 0"]))
    cases.append(("no W key", write_json("nokey.json", {"M": [[1]]}), ["exactly one of"]))
    for name, path, needles in cases:
        p = run(["--matrix", path, "--json"], expect=2)
        check("error %s: exit 2" % name, p.returncode == 2)
        check("error %s: nothing on stdout" % name, p.stdout == "")
        for s in [path] + needles:
            check("error %s: message names %r" % (name, s), s in p.stderr, p.stderr)
    # Wrong n.
    p = run(["--matrix", write_json("three.json", {"W": [[1 / 3] * 3] * 3}), "--agents", "4"], expect=2)
    check("wrong n (--agents): exit 2", p.returncode == 2 and "--agents = 4" in p.stderr, p.stderr)
    p = run(["--topology", "hypercube", "--agents", "6"], expect=2)
    check("wrong n (hypercube): exit 2", p.returncode == 2 and "power of two" in p.stderr and "6" in p.stderr, p.stderr)
    p = run(["--topology", "ring", "--agents", "2"], expect=2)
    check("wrong n (ring of 2): exit 2", p.returncode == 2 and "n >= 3" in p.stderr, p.stderr)
    # Disconnected graph.
    edges = write_text("two.edges", "0 1\n2 3\n")
    p = run(["--edges", edges], expect=2)
    check("disconnected edge list: exit 2", p.returncode == 2 and "2 components" in p.stderr and edges in p.stderr, p.stderr)
    doc = run_json(["--edges", edges, "--allow-disconnected"], "disconnected allowed")
    if doc is not None:
        check("disconnected allowed: connected false, rho_below_one false",
              doc["connected"] is False and doc["rho_below_one"] is False)
        close("disconnected allowed: rho = 1", doc["rho"], 1.0, dense_bound(doc))
    p = run(["--topology", "erdos-renyi", "--agents", "30", "-p", "0.01", "--seed", "1"], expect=2)
    check("disconnected random graph: exit 2", p.returncode == 2 and "components" in p.stderr, p.stderr)
    # Unknown names.
    for args, needle in [(["--topology", "no-such", "--agents", "4"], "no-such"),
                         (["--topology", "ring", "--agents", "4", "--weights", "magic"], "magic"),
                         (["--topology", "ring", "--agents", "4", "--engine", "gpu"], "gpu")]:
        p = run(args, expect=2)
        check("unknown %s: exit 2" % needle, p.returncode == 2 and needle in p.stderr and "one of" in p.stderr, p.stderr)
    for args, name in [([], "no source"), (["--matrix", "/nonexistent/w.json"], "missing file"),
                       (["--topology", "ring", "--agents", "abc"], "CLI11 parse error"),
                       (["--topology", "ring", "--agents", "5", "--matrix", "x.json", "--connectivity", "y.json"], "two sources"),
                       (["--matrix", os.path.join(REF, "connectivity_n5_ring.json"), "--weights", "uniform"], "weights with matrix")]:
        p = run(args, expect=2)
        check("%s: exit 2" % name, p.returncode == 2, p.stderr)


def test_write():
    out = os.path.join(TMP, "w5.json")
    p = run(["--topology", "paper-bipartite", "--write", out, "--json"], expect=0)
    check("--write: exit 0", p.returncode == 0)
    if p.returncode == 0:
        with open(out) as f:
            w = json.load(f)
        check("--write: {\"W\"} equals the printed W", w == {"W": json.loads(p.stdout)["W"]})
        doc = run_json(["--matrix", out], "--write round trip")
        if doc is not None:
            check("--write round trip: same rho", doc["rho"] == json.loads(p.stdout)["rho"])
    bad = os.path.join(TMP, "never.json")
    p = run(["--topology", "hypercube", "--agents", "6", "--write", bad], expect=2)
    check("--write with bad input: no file", p.returncode == 2 and not os.path.exists(bad))
    p = run(["--topology", "ring", "--agents", "5", "--write", "/nonexistent-dir/w.json"], expect=2)
    check("--write unwritable: exit 2, nothing printed", p.returncode == 2 and p.stdout == "", p.stderr)


def test_text_and_reproducibility():
    p = run(["--topology", "paper-ring"], expect=0)
    check("text: exit 0", p.returncode == 0)
    check("text: readable report", "rho = ||W - J/n||_2" in p.stdout and "doubly stochastic" in p.stdout
          and "seed 0" in p.stdout, p.stdout[:300])
    try:
        json.loads(p.stdout)
        check("text: not JSON", False)
    except ValueError:
        check("text: not JSON", True)
    a = run(["--topology", "erdos-renyi", "--agents", "25", "--connected", "--seed", "5", "--json"], expect=0)
    b = run(["--topology", "erdos-renyi", "--agents", "25", "--connected", "--seed", "5", "--json"], expect=0)
    c = run(["--topology", "erdos-renyi", "--agents", "25", "--connected", "--seed", "6", "--json"], expect=0)
    check("same seed, same output", a.returncode == 0 and a.stdout == b.stdout)
    check("other seed, other graph", c.returncode == 0 and json.loads(a.stdout)["W"] != json.loads(c.stdout)["W"])


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print("usage: test_graph_cli.py <path-to-mdnpg> <reference-data-dir>")
        sys.exit(2)
    MDNPG, REF = sys.argv[1], sys.argv[2]
    PATHS = []
    for t in [test_help, test_pinned_topologies, test_closed_forms, test_paper_files, test_unseen_matrices,
              test_degenerate_and_nonsymmetric, test_engines_agree, test_large_n, test_errors, test_write,
              test_text_and_reproducibility]:
        try:
            t()
        except Exception as e:  # a crash in one group is a failure, not the end of the run
            check(t.__name__ + " ran", False, repr(e))
    print("%d passed, %d failed" % (PASSED, FAILED))
    sys.exit(1 if FAILED else 0)
