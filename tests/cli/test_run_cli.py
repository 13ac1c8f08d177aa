"""mdnpg run and mdnpg trace from the command line: reproducibility (same seed, any thread count),
the pinned exit codes for invalid options, traces (complete, interrupted, corrupted).

Run as: python3 test_run_cli.py <path to mdnpg> <reference data dir>
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import check, finish, run  # noqa: E402

tmp = tempfile.mkdtemp(prefix="mdnpg-run-")




def read(path):
    with open(path) as f:
        return f.read()


base = ["run", "--env", "garnet-multitask", "--iterations", "15", "--seed", "5"]
a, b, c = (os.path.join(tmp, x) for x in ("a.csv", "b.csv", "c.csv"))
rc1, _, e1 = run(*base, "--csv", a)
rc2, _, e2 = run(*base, "--csv", b, "--threads", "2")
rc3, _, e3 = run(*base[:-1], "6", "--csv", c)
check("runs exit 0", rc1 == rc2 == rc3 == 0, e1 + e2 + e3)
# The first line records the configuration (which includes --threads); the data must be identical.
check("same seed, 1 vs 2 threads: identical CSV", read(a).splitlines()[1:] == read(b).splitlines()[1:])
check("the CSV records the configuration", '"threads":2' in read(b).splitlines()[0] and '"momentum":0.2' in read(b).splitlines()[0])
check("another seed differs", read(a).splitlines()[2:] != read(c).splitlines()[2:])

for algo in ["mdpgt", "exact-npg", "exact-gt", "noisy-npg", "entropy-pg", "centralized-pg", "centralized-npg"]:
    rc, out, err = run("run", "--env", "garnet-multitask", "--iterations", "3", "--algorithm", algo)
    check(f"algorithm {algo} runs", rc == 0 and "theta_out" in out, err[:300])
for algo in ["srvr-npg", "ppo", "mdnpg"]:
    rc, out, err = run("run", "--env", "gridworld-unit", "--agents", "1", "--iterations", "3", "--algorithm", algo)
    check(f"single-agent {algo} runs", rc == 0, err[:300])

for args, what in [(["--horizon", "-3"], "negative horizon"), (["--env", "garnet-multitask", "--rewards", "unit"], "rewards for garnet"),
                   (["--momentum", "1.5"], "beta > 1"), (["--step-size", "-1"], "negative eta"),
                   (["--algorithm", "nosuch"], "unknown algorithm"), (["--agents", "3"], "gridworld-multitask needs 5"),
                   (["--batch", "0"], "B = 0"), (["--topology", "nosuch"], "unknown topology"),
                   (["--trace-level", "weird"], "unknown trace level")]:
    rc, out, err = run("run", "--iterations", "2", *args)
    check(f"exit 2: {what}", rc == 2 and out == "" and err.strip() != "", f"rc={rc} err={err[:200]}")

# --help lists every algorithm of the method registry, each with its description and options. The
# registry's list comes from the binary itself (the message for an unknown --algorithm names every
# registered method), so a method added to the registry without its help entry fails here.
rc, _, err = run("run", "--algorithm", "no-such-method")
listed = err.split("one of ", 1)[1].strip().split(", ") if rc == 2 and "one of " in err else []
check("unknown algorithm: exit 2 with the registered names", rc == 2 and len(listed) >= 10 and "mdnpg" in listed, err)
rc, helptext, err = run("run", "--help")
algos = helptext.split("Algorithms (--algorithm NAME)", 1)[1] if "Algorithms (--algorithm NAME)" in helptext else ""
for name in listed:
    entry = [ln for ln in algos.splitlines() if ln.startswith("  " + name + " ")]
    check(f"--help lists algorithm {name} with a description", rc == 0 and len(entry) == 1 and len(entry[0].split()) > 2,
          algos[:300])
check("--help lists no algorithm the registry lacks",
      sorted(ln.split()[0] for ln in algos.splitlines() if ln.startswith("  ") and not ln.startswith("   ")) == sorted(listed),
      algos[:300])
# Every option an algorithm lists in --help is a flag of mdnpg run.
for opt in {o.strip().rstrip(",") for ln in algos.splitlines() if "options:" in ln for o in ln.split("options:")[1].split()}:
    if opt != "none":
        check(f"option {opt} of an algorithm is a flag", ("  " + opt + " ") in helptext.split("Algorithms (")[0], opt)
# Each registered algorithm runs on a model it accepts (single-agent methods on the n = 1 gridworld).
for name in listed:
    rc, out, err = run("run", "--env", "gridworld-unit", "--iterations", "2", "--algorithm", name)
    check(f"registered algorithm {name} runs", rc == 0 and "theta_out" in out, err[:300])

# Options rejected by a baseline before its first iteration leave no trace file behind.
nofile = os.path.join(tmp, "never.trace")
rc, out, err = run("run", "--env", "gridworld", "--algorithm", "ppo", "--ppo-epochs", "0", "--trace", nofile)
check("rejected baseline options: exit 2, no trace file", rc == 2 and not os.path.exists(nofile), err)

# Traces: complete, interrupted (cut in the middle of a block), corrupted.
tr = os.path.join(tmp, "t.trace")
rc, _, err = run(*base, "--trace", tr, "--trace-level", "full")
rc2, out, err2 = run("trace", tr)
check("trace complete", rc == 0 and rc2 == 0 and "16 iterations (complete)" in out, out + err2)
import json as _json
jo = os.path.join(tmp, "t.json")
rc3, _, err3 = run("trace", tr, "--json", jo)
tj = _json.load(open(jo)) if rc3 == 0 else {}
check("trace JSON export has every state", rc3 == 0 and len(tj.get("states", [])) == 16 and tj["complete"] and
      len(tj["states"][3]["theta"]) == 5 and tj["config"]["iterations"] == 15, err3)
data = open(tr, "rb").read()
cut = os.path.join(tmp, "cut.trace")
open(cut, "wb").write(data[: len(data) // 2])
rc, out, err = run("trace", cut, "--csv", os.path.join(tmp, "cut.csv"))
check("interrupted trace: warning and marked iteration", rc == 0 and "interrupted" in err and "INCOMPLETE" in read(os.path.join(tmp, "cut.csv")), err)
bad = bytearray(data)
bad[len(bad) // 2] ^= 0xFF
badp = os.path.join(tmp, "bad.trace")
open(badp, "wb").write(bytes(bad))
rc, out, err = run("trace", badp)
check("corrupted trace rejected with exit 2", rc == 2 and ("checksum" in err or "ITER" in err or "payload" in err), err)
rc, out, err = run("trace", os.path.join(tmp, "missing.trace"))
check("missing trace exit 2", rc == 2, err)

# A run whose iterates overflow (eta = 1e300: ||theta^1 - theta^0||^2 = inf) stops with its status:
# exit 4, a line on stderr, "status" in the JSON, a "# status" line in the CSV, the trace's status.
dj, dc, dt = (os.path.join(tmp, x) for x in ("div.json", "div.csv", "div.trace"))
rc, out, err = run("run", "--step-size", "1e300", "--iterations", "5", "--json", dj, "--csv", dc, "--trace", dt)
st = _json.load(open(dj))["status"] if os.path.exists(dj) else {}
check("diverged run: exit 4 and the status on stderr", rc == 4 and "diverged at t = 0" in err, err)
check("diverged run: JSON status names iteration and quantity",
      st.get("state") == "diverged" and st.get("iteration") == 0 and "theta" in st.get("quantity", "") and
      st.get("value") == "inf", str(st))
check("diverged run: no non-finite record", os.path.exists(dj) and _json.load(open(dj))["records"] == [])
check("diverged run: CSV says so", os.path.exists(dc) and "# status: diverged" in read(dc), read(dc)[:300] if os.path.exists(dc) else "")
rc, out, err = run("trace", dt)
check("diverged run: the trace keeps the status", rc == 0 and "status: diverged at t = 0" in out, out + err)
# Negative control: the default step completes, status completed.
rc, out, err = run("run", "--iterations", "3", "--json", dj)
check("completed run: exit 0, status completed", rc == 0 and _json.load(open(dj))["status"] == {"state": "completed"}, err)

# --exact-every K: exact record fields (V and grad V at the mean and the copies, the estimator
# errors) at t = 0, K, 2K, ... and T only, null elsewhere; the run itself is the same for every K.
import json  # noqa: E402
EXACT_KEYS = ["value_at_mean", "grad_norm2_avg", "grad_norm2_at_mean", "estimator_error", "mean_estimator_error"]
docs = {}
for K in (1, 3, 0):
    path = os.path.join(tmp, "every%d.json" % K)
    rc, out, err = run("run", "--env", "garnet-multitask", "--iterations", "7", "--seed", "4", "--exact-every", str(K),
                       "--json", path)
    check(f"--exact-every {K}: exit 0", rc == 0, err[:300])
    if rc == 0:
        docs[K] = json.loads(read(path))
if len(docs) == 3:
    check("--exact-every is in the config", docs[3]["config"].get("exact_every") == 3)
    for K in (3, 0):
        for r1, rk in zip(docs[1]["records"], docs[K]["records"]):
            t = r1["t"]
            exact_here = K > 0 and (t % K == 0 or t == 7)
            same_rest = all(r1[k] == rk[k] for k in r1 if k not in EXACT_KEYS)
            exact_ok = all((rk[k] == r1[k]) if exact_here else (rk[k] is None) for k in EXACT_KEYS)
            check(f"--exact-every {K}, t = {t}: other fields identical, exact fields {'kept' if exact_here else 'null'}",
                  same_rest and exact_ok, json.dumps(rk)[:300])
for args, what in [(["--exact-every", "-1"], "--exact-every -1"),
                   (["--exact-every", "2", "--trace", os.path.join(tmp, "x.trace"), "--trace-level", "exact"],
                    "--exact-every 2 with --trace-level exact")]:
    rc, out, err = run("run", "--env", "garnet-multitask", "--iterations", "2", *args)
    check(f"exit 2: {what}", rc == 2 and "--exact-every" in err and not os.path.exists(os.path.join(tmp, "x.trace")),
          f"rc={rc} err={err[:200]}")

# The factored cooperative navigation (tabular/factored.hpp): the paper's n = 5, exact records,
# reproducible over thread counts; methods outside the MDNPG loop and the exact detail are refused.
fa, fb = os.path.join(tmp, "fa.json"), os.path.join(tmp, "fb.json")
rc1, _, e1 = run("run", "--env", "coop-nav-factored", "--iterations", "4", "--json", fa)
rc2, _, e2 = run("run", "--env", "coop-nav-factored", "--iterations", "4", "--json", fb, "--threads", "2")
check("coop-nav-factored runs (5 agents)", rc1 == rc2 == 0, e1 + e2)
if rc1 == rc2 == 0:
    da, db = json.loads(read(fa)), json.loads(read(fb))
    check("coop-nav-factored: 1 vs 2 threads give identical records", da["records"] == db["records"])
    check("coop-nav-factored: exact V recorded at every t", all(r["value_at_mean"] is not None for r in da["records"]))
rc, out, err = run("run", "--env", "coop-nav-factored", "--iterations", "2", "--rewards", "unit")
check("exit 2: --rewards with coop-nav-factored", rc == 2 and "--rewards" in err, f"rc={rc} err={err[:200]}")
for args, what in [(["--algorithm", "entropy-pg"], "entropy-pg on a factored model"),
                   (["--trace", os.path.join(tmp, "f.trace"), "--trace-level", "exact"], "exact detail of a factored model")]:
    rc, out, err = run("run", "--env", "coop-nav-factored", "--iterations", "2", *args)
    check(f"exit 2: {what}", rc == 2 and "factored" in err and not os.path.exists(os.path.join(tmp, "f.trace")),
          f"rc={rc} err={err[:200]}")

finish()
