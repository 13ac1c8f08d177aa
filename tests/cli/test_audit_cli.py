#!/usr/bin/env python3
"""`mdnpg audit` against an outside implementation, and `mdnpg run` on the user's own files.

Usage: python3 tests/cli/test_audit_cli.py <path to mdnpg> <reference data dir>
Needs numpy (python3-numpy, installed by `.ci/setup.sh --tests`) for the outside implementation
tests/reference/mdnpg_reference.py.

1. Models and W the toolkit has never seen (drawn here with numpy from fixed seeds: S = 4,
   A = 3, H = 5, transition rows with zeros, rewards in [-1, 1]; a symmetric doubly stochastic W
   on a path of three agents).
2. The outside implementation's faithful traces (three preconditioners, two seeds) must be
   consistent: exit 0, every check compared, max ratio < 1. Each injected bug must be flagged:
   exit 3, the first violation naming the check the bug breaks. The off-policy variant is
   consistent (its estimators are computed from the trajectories it recorded: action 0 at every
   step) and the sampling test must see it (z > 5, while the faithful traces have |z| < 4: about
   N(0, 1), beyond 4 with probability 6e-5).
3. Invalid traces exit 2 naming the field, with nothing written to --json.
4. The pinned command (and its --spec rerun) `mdnpg run --algorithm exact-gt --mdp a.json --mdp b.json --mdp c.json
   --matrix W.json --json out.json` against the outside exact-gt: every record key compared with
   a mollified relative tolerance 1e-9 (both sides are sums of O(H S A T n) double terms, ~1e-13
   apart; a wrong formula, order of mixing or index convention is O(1e-3) or more here).
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "reference"))

from cli_harness import check, finish, run  # noqa: E402

import numpy as np  # noqa: E402

import mdnpg_reference as ref  # noqa: E402

S, A, H = 4, 3, 5


def random_model(seed):
    rng = np.random.default_rng(seed)
    P = rng.random((S, A, S))
    P[rng.random((S, A, S)) < 0.35] = 0.0
    for s in range(S):
        for a in range(A):
            if P[s, a].sum() == 0:
                P[s, a, rng.integers(S)] = 1.0
            P[s, a] /= P[s, a].sum()
    r = rng.uniform(-1, 1, (S, A))
    rho0 = rng.random(S)
    rho0 /= rho0.sum()
    return {"name": "user-model-%d" % seed, "num_states": S, "num_actions": A, "transitions": P.tolist(),
            "rewards": r.tolist(), "initial_distribution": rho0.tolist(), "gamma": 0.9, "horizon": H}


def write(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


def main():
    tmp = tempfile.mkdtemp(prefix="mdnpg-audit-")
    files = []
    for i, seed in enumerate((11, 12, 13)):
        files.append(os.path.join(tmp, "abc"[i] + ".json"))
        write(files[-1], random_model(seed))
    W = [[2 / 3, 1 / 3, 0.0], [1 / 3, 1 / 3, 1 / 3], [0.0, 1 / 3, 2 / 3]]
    wfile = os.path.join(tmp, "W.json")
    write(wfile, {"W": W})
    models = [ref.Model(f) for f in files]

    # The reference's own gradient (policy gradient theorem, numpy) against exact_reference's
    # complex-step route: the two must agree before either is trusted.
    th = np.random.default_rng(5).normal(size=S * A)
    g_np = ref.value_and_gradient(models[0], th)[1]
    with open(files[0]) as f:
        m0 = ref.exact_reference.load_model(json.load(f))
    g_cs = np.array(ref.exact_reference.exact_by_recursion(m0, th.reshape(S, A).tolist())["gradient"]).reshape(-1)
    check("reference gradient: two routes agree", np.max(np.abs(g_np - g_cs)) < 1e-12, str(np.max(np.abs(g_np - g_cs))))

    def trace(name, bug="none", kind="damped", seed=1, **kw):
        opts = dict(T=6, eta=0.1, beta=0.3, B=3, b=0.25, kind=kind, eps=0.1, seed=seed)
        opts.update(kw)
        t = ref.run_mdnpg(models, W, bug=bug, **opts)
        t["models"] = [os.path.basename(f) for f in files]
        path = os.path.join(tmp, name + ".json")
        write(path, t)
        return path

    def audit(path, *extra):
        rep = os.path.join(tmp, "report.json")
        if os.path.exists(rep):
            os.remove(rep)
        code, out, err = run("audit", path, "--json", rep, *extra)
        report = json.load(open(rep)) if os.path.exists(rep) else None
        return code, out, err, report

    # 2. Faithful traces.
    for kind in ("damped", "identity", "sampled-damped"):
        for seed in (1, 2):
            code, out, err, rep = audit(trace("faithful-%s-%d" % (kind, seed), kind=kind, seed=seed))
            check("faithful %s seed %d: exit 0" % (kind, seed), code == 0, out + err)
            if rep:
                counts = {c["check"]: c for c in rep["checks"]}
                check("faithful %s: every check compared" % kind,
                      all(counts[c]["compared"] > 0 for c in ("trajectory", "v", "y", "d", "theta")), str(counts))
                check("faithful %s: max ratio < 1" % kind, all(c["max_ratio"] < 1 for c in rep["checks"]), str(counts))
                check("faithful %s: sampling |z| < 4" % kind, abs(rep["sampling_test"]["z"]) < 4,
                      str(rep["sampling_test"]))

    # Each injected bug, and the check that must catch it first.
    expected = {"no-importance-weight": "v", "momentum-swapped": "v", "no-tracking-correction": "y",
                "mix-after-step": "theta", "fisher-stale": "d", "baseline-ignored": "v",
                "impossible-transition": "trajectory"}
    for bug, first in expected.items():
        code, out, err, rep = audit(trace("bug-" + bug, bug=bug))
        check("bug %s: exit 3" % bug, code == 3, out + err)
        if rep:
            v = rep["violations"][0] if rep["violations"] else {}
            check("bug %s: first violation in %s" % (bug, first), v.get("check") == first, json.dumps(v))
            check("bug %s: not consistent" % bug, rep["consistent"] is False)
        check("bug %s: stderr names the check" % bug, err.startswith("mdnpg audit: " + first), err)

    code, out, err, rep = audit(trace("off-policy", bug="off-policy-actions"))
    check("off-policy: consistent (exit 0)", code == 0, out + err)
    if rep:
        check("off-policy: the sampling test sees it (z > 5)", rep["sampling_test"]["z"] > 5,
              str(rep["sampling_test"]))

    # A one-ulp-scale change is within tolerance, a 1e-6 relative one is not (sensitivity).
    good = json.load(open(trace("faithful-edit")))
    x = good["iterations"][3]["theta"][1][4]
    good["iterations"][3]["theta"][1][4] = float(np.nextafter(x, np.inf))
    p = os.path.join(tmp, "ulp.json")
    write(p, good)
    code, _, _, _ = audit(p)
    check("one ulp of theta: consistent", code == 0)
    good["iterations"][3]["theta"][1][4] = x * (1 + 1e-6) + 1e-9
    write(p, good)
    code, _, err, rep = audit(p)
    check("theta off by 1e-6: violation", code == 3 and rep and rep["violations"][0]["check"] == "theta", err)

    # 3. Invalid traces: exit 2, the field named, no report written.
    base = json.load(open(trace("faithful-base")))
    cases = []
    c = json.loads(json.dumps(base)); c["format"] = "mdnpg-audit-0"; cases.append(("format", c))
    c = json.loads(json.dumps(base)); del c["W"]; cases.append(("W", c))
    c = json.loads(json.dumps(base)); c["W"] = [[1.0]]; cases.append(("W", c))
    c = json.loads(json.dumps(base)); c["iterations"][2]["t"] = 5; cases.append(("iterations[2].t", c))
    c = json.loads(json.dumps(base)); c["iterations"][1]["v"][0] = c["iterations"][1]["v"][0][:-1]
    cases.append(("iterations[1].v", c))
    c = json.loads(json.dumps(base)); c["iterations"][0]["trajectories"][1] = []; cases.append(("trajectories", c))
    c = json.loads(json.dumps(base)); c["preconditioner"] = {"kind": "damped", "damping": -1}
    cases.append(("preconditioner.damping", c))
    c = json.loads(json.dumps(base)); c["models"][0] = "missing.json"; cases.append(("missing.json", c))
    c = json.loads(json.dumps(base)); c["iterations"][1]["theta"][0][0] = "NaN"; cases.append(("theta", c))
    for field, c in cases:
        p = os.path.join(tmp, "bad.json")
        write(p, c)
        code, out, err, rep = audit(p)
        check("invalid %s: exit 2" % field, code == 2, out + err)
        check("invalid %s: named" % field, field in err, err)
        check("invalid %s: no report" % field, rep is None)
    with open(os.path.join(tmp, "bad.json"), "w") as f:
        f.write('{"format": "mdnpg-audit-1", ')
    code, out, err, rep = audit(os.path.join(tmp, "bad.json"))
    check("truncated JSON: exit 2", code == 2 and "JSON" in err, err)

    # 4. The pinned command (and its --spec rerun) on the unseen models and W, against the outside exact-gt.
    out_json = os.path.join(tmp, "out.json")
    code, out, err = run("run", "--algorithm", "exact-gt", "--mdp", files[0], "--mdp", files[1], "--mdp", files[2],
                         "--matrix", wfile, "--json", out_json, "--iterations", "12", "--step-size", "0.5")
    check("pinned run: exit 0", code == 0, err)
    if code == 0:
        got = json.load(open(out_json))
        want = ref.run_exact_gt(models, W, 12, 0.5)
        check("pinned run: T + 1 records", len(got["records"]) == 13, str(len(got["records"])))
        worst = (0.0, "")
        for g, w in zip(got["records"], want):
            for k, y in w.items():
                e = abs(g[k] - y) / max(abs(y), 1.0)
                if e > worst[0]:
                    worst = (e, "t=%d %s: %r vs %r" % (w["t"], k, g[k], y))
        check("pinned run: every record within 1e-9 of the outside exact-gt", worst[0] <= 1e-9, worst[1])
        check("pinned run: the models recorded", got["config"].get("models") == files, str(got["config"].get("models")))
        moved = got["records"][-1]["value_at_mean"] - got["records"][0]["value_at_mean"]
        check("pinned run: the value moves (the comparison is not of a constant)", abs(moved) > 1e-3, str(moved))

    # --spec: the results file reproduces itself bit for bit; a changed model file is refused.
    if code == 0:
        again = os.path.join(tmp, "again.json")
        c2, _, e2 = run("run", "--spec", out_json, "--json", again)
        check("--spec results.json: exit 0", c2 == 0, e2)
        if c2 == 0:
            check("--spec: bit-identical records and config",
                  json.load(open(again))["records"] == got["records"] and json.load(open(again))["config"] == got["config"])
        c3, _, e3 = run("run", "--spec", out_json, "--iterations", "3")
        check("--spec with a run flag: exit 2", c3 == 2 and "--iterations" in e3, e3)
        saved = open(files[1]).read()
        with open(files[1], "w") as f:
            f.write(saved.replace("0.9", "0.8", 1))
        c4, _, e4 = run("run", "--spec", out_json, "--json", again)
        check("--spec after a model file changed: exit 2 naming it", c4 == 2 and "b.json" in e4 and "sha256" in e4, e4)
        with open(files[1], "w") as f:
            f.write(saved)

    # User inputs refused with exit 2 and the file named.
    bad_w = os.path.join(tmp, "W4.json")
    write(bad_w, {"W": np.full((4, 4), 0.25).tolist()})
    code, out, err = run("run", "--algorithm", "exact-gt", "--mdp", files[0], "--mdp", files[1], "--mdp", files[2],
                         "--matrix", bad_w)
    check("W of the wrong size: exit 2 naming it", code == 2 and "W4.json" in err and "4 x 4" in err and "n = 3" in err, err)
    rows = os.path.join(tmp, "Wrows.json")
    write(rows, {"W": [[0.5, 0.5, 0.0], [0.5, 0.4, 0.0], [0.0, 0.0, 1.0]]})
    code, out, err = run("run", "--algorithm", "exact-gt", "--mdp", files[0], "--mdp", files[1], "--mdp", files[2],
                         "--matrix", rows)
    check("W row not summing to 1: exit 2 naming the row", code == 2 and "[1]" in err and "row sum" in err, err)
    other = random_model(99)
    other["num_actions"] = 2
    other["transitions"] = [row[:2] for row in other["transitions"]]
    other["rewards"] = [row[:2] for row in other["rewards"]]
    ofile = os.path.join(tmp, "other.json")
    write(ofile, other)
    code, out, err = run("run", "--mdp", files[0], "--mdp", ofile)
    check("models of different A: exit 2 naming the file", code == 2 and "other.json" in err and "num_actions" in err, err)
    code, out, err = run("run", "--mdp", files[0], "--env", "coop-nav")
    check("--mdp with --env: exit 2", code == 2 and "--env" in err, err)
    code, out, err = run("run", "--mdp", files[0], "--mdp", files[1], "--agents", "3")
    check("--agents not matching: exit 2", code == 2 and "--agents" in err, err)
    finish()


if __name__ == "__main__":
    main()
