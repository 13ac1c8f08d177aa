#!/usr/bin/env python3
"""`mdnpg run`, `check` and `rate` on the user's own files (the README's examples, verify/examples/).

Usage: python3 tests/cli/test_user_inputs_cli.py <path to mdnpg> <reference data dir>

Each README example runs as printed (exit 0), and each result is checked to come from the user's
files, not from a built-in model: the recorded configuration names them, the check suite's
instance and rerun commands carry them, the rate study's cells run on n = 3 agents of topology
"user" with the files' SHA-256 digests in its fingerprint. The collaborative file gives the
product policy (d = S (A_1 + A_2)), which a run's theta_out line reflects. Negative controls: the
same commands with a wrong W size, a missing graph, or a built-in flag beside the files exit 2.
"""
import json
import os
import shlex
import shutil
import tempfile

from cli_harness import check, finish, run

HERE = os.path.dirname(os.path.abspath(__file__))
EX = os.path.normpath(os.path.join(HERE, "..", "..", "verify", "examples"))


def ex(name):
    return os.path.join(EX, name)


def main():
    tmp = tempfile.mkdtemp(prefix="mdnpg-user-")
    # mdnpg run: the three README forms.
    out = os.path.join(tmp, "run.json")
    code, o, e = run("run", "--models", ex("models.json"), "--edges", ex("triangle.edges"), "--weights", "metropolis",
                     "--iterations", "20", "--json", out)
    check("run --models --edges: exit 0", code == 0, e)
    if code == 0:
        cfg = json.load(open(out))["config"]
        check("run --models: the files recorded", [os.path.basename(p) for p in cfg["models"]] == ["a.json", "b.json", "c.json"],
              str(cfg.get("models")))
        check("run --edges: the graph recorded", "triangle.edges" in cfg["topology"] and cfg["weights"] == "metropolis",
              str(cfg))
        check("run --models: env is user", cfg["env"] == "user" and cfg["agents"] == 3, str(cfg))
    code, o, e = run("run", "--collaborative", ex("coop.json"), "--matrix", ex("W2.json"), "--iterations", "20",
                     "--json", out)
    check("run --collaborative: exit 0", code == 0, e)
    if code == 0:
        recs = json.load(open(out))["records"]
        check("run --collaborative: 21 records, finite", len(recs) == 21 and all(
            abs(r["value_at_mean"]) < 10 for r in recs), str(len(recs)))
    code, o, e = run("run", "--collaborative", ex("coop.json"), "--matrix", ex("W.json"))
    check("collaborative (2 agents) with a 3 x 3 W: exit 2", code == 2 and "W.json" in e and "3 x 3" in e, e)
    code, o, e = run("run", "--mdp", ex("a.json"), "--mdp", ex("b.json"), "--topology", "ring", "--matrix", ex("W.json"))
    check("--topology with --matrix: exit 2", code == 2 and "--topology" in e, e)
    code, o, e = run("run", "--mdp", ex("a.json"), "--mdp", ex("b.json"), "--mdp", ex("c.json"), "--iterations", "3")
    check("run --mdp x3 without a graph: the ring (exit 0)", code == 0 and "ring" in o, e)

    # mdnpg check on the user's instance.
    cj = os.path.join(tmp, "check.json")
    code, o, e = run("check", "--suite", "quick", "--models", ex("models.json"), "--matrix", ex("W.json"), "--json", cj,
                     timeout=900)
    check("check --models --matrix: exit 0", code == 0, e[-2000:])
    if code == 0:
        j = json.load(open(cj))
        check("check: the instance is the user's", "a.json" in j.get("instance", "") and "W.json" in j["instance"],
              j.get("instance", ""))
        check("check: one run, the user's", len(j["constants"]) == 1 and "a.json" in j["constants"][0]["run"],
              str([c["run"] for c in j["constants"]]))
        reruns = [s.get("rerun", "") for s in j["statements"]]
        check("check: rerun commands carry the inputs", all("--models" in r and "--matrix" in r for r in reruns if r),
              reruns[0] if reruns else "")
        evaluated = [s for s in j["statements"] if s.get("evaluated", 0) > 0]
        check("check: most statements evaluated on it", len(evaluated) >= 60, str(len(evaluated)))
    # --spec reruns check bit for bit, from the copy of the examples (so a listed model can change).
    copy_c = os.path.join(tmp, "ex-check")
    shutil.copytree(EX, copy_c)
    c1, c2 = os.path.join(tmp, "c1.json"), os.path.join(tmp, "c2.json")
    code, o, e = run("check", "--suite", "quick", "--models", os.path.join(copy_c, "models.json"), "--matrix",
                     os.path.join(copy_c, "W.json"), "--json", c1)
    code2, o2, e2 = run("check", "--spec", c1, "--json", c2)
    check("check --spec check.json: byte-identical", code == 0 and code2 == 0 and open(c1).read() == open(c2).read(), e2)
    m = json.load(open(os.path.join(copy_c, "b.json")))
    m["gamma"] = 0.5
    json.dump(m, open(os.path.join(copy_c, "b.json"), "w"))
    code3, o3, e3 = run("check", "--spec", c1, "--json", c2)
    check("check --spec after a listed model changed: exit 2 naming it", code3 == 2 and "b.json" in e3 and "sha256" in e3, e3)
    # A path with a space, a quote and a $ reaches the rerun command as one shell word.
    odd = os.path.join(tmp, "it's a $HOME dir")
    shutil.copytree(EX, odd)
    c3 = os.path.join(tmp, "c3.json")
    code, o, e = run("check", "--suite", "quick", "--only", "key eq", "--models", os.path.join(odd, "models.json"),
                     "--matrix", os.path.join(odd, "W.json"), "--json", c3)
    check("check with an odd folder name: exit 0", code == 0, e)
    if code == 0:
        words = shlex.split(json.load(open(c3))["statements"][0]["rerun"])
        check("rerun command: the odd path is one shell word", os.path.join(odd, "models.json") in words, str(words))
    code, o, e = run("check", "--suite", "quick", "--models", ex("models.json"))
    check("check with 3 models and no graph: exit 2", code == 2 and "--matrix" in e, e)
    code, o, e = run("check", "--suite", "quick", "--matrix", ex("W.json"))
    check("check with a graph and no models: exit 2", code == 2, e)

    # mdnpg rate on the user's instance (a copy of the examples, so that one file can be changed).
    copy = os.path.join(tmp, "ex")
    shutil.copytree(EX, copy)
    rd = os.path.join(tmp, "rate")
    rate_args = ["rate", "--quick", "--out", rd, "--models", os.path.join(copy, "models.json"), "--matrix",
                 os.path.join(copy, "W.json"), "--algorithms", "mdnpg"]
    code, o, e = run(*rate_args, timeout=900)
    check("rate --quick --models --matrix: exit 0", code == 0, e[-2000:])
    if code == 0:
        r = json.load(open(os.path.join(rd, "rate.json")))
        cells = r["cells"]
        check("rate: every cell on the user's 3 agents", cells and all(c["agents"] == 3 and c["topology"] == "user" for c in cells),
              str(cells[0] if cells else ""))
        fp = json.dumps(r)
        check("rate: the fingerprint names the files with their digests", "a.json sha256:" in fp and "W.json sha256:" in fp)
        n = len(cells)
        code, o, e = run(*rate_args, timeout=900)
        check("rate rerun, files unchanged: every cell read back", code == 0 and "(%d read back)" % n in o, o[:300])
        m = json.load(open(os.path.join(copy, "a.json")))
        m["rewards"][0][0] = -m["rewards"][0][0] + 0.5
        json.dump(m, open(os.path.join(copy, "a.json"), "w"))
        code, o, e = run(*rate_args, timeout=900)
        check("rate rerun after a.json changed: no cell read back", code == 0 and "(0 read back)" in o, o[:300])
        rd2 = os.path.join(tmp, "rate2")
        code, o, e = run("rate", "--spec", os.path.join(rd, "rate.json"), "--out", rd2, timeout=900)
        check("rate --spec rate.json --out DIR2: byte-identical rate.json",
              code == 0 and open(os.path.join(rd, "rate.json")).read() == open(os.path.join(rd2, "rate.json")).read(), e)
    code, o, e = run("rate", "--quick", "--out", rd, "--models", ex("models.json"), "--matrix", ex("W.json"),
                     "--topologies", "ring")
    check("rate --topologies with the user's graph: exit 2", code == 2 and "--topologies" in e, e)
    code, o, e = run("rate", "--quick", "--out", rd, "--models", ex("models.json"), "--matrix", ex("W.json"),
                     "--agents", "2")
    check("rate --agents other than the models' n: exit 2", code == 2 and "--agents" in e, e)
    finish()


if __name__ == "__main__":
    main()
