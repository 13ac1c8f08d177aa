"""Command-line behaviour of mdnpg: help on every subcommand, the pinned exit codes, the
round trip of --write-model, Cassandra input, escaping of hostile names, and no partial output.

Run as: python3 test_cli_basics.py <path to mdnpg> <reference data dir>
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import check, finish, run  # noqa: E402





tmp = tempfile.mkdtemp(prefix="mdnpg-cli-")

# Help: the program and every subcommand.
rc, out, _ = run()
check("no args lists commands", rc == 0 and "exact" in out and "graph" in out, out)
for sub in ["exact", "graph"]:
    rc, out, err = run(sub, "--help")
    check(f"{sub} --help", rc == 0 and "--" in out, f"rc={rc} out={out[:200]} err={err[:200]}")

# Usage errors exit 2 with a message on stderr and nothing on stdout.
for args, what in [(["nosuchcommand"], "unknown command"),
                   (["exact", "--precision", "octuple"], "invalid option value"),
                   (["exact", "--no-such-option"], "unknown option"),
                   (["exact", "--env", "nosuchenv"], "unknown environment"),
                   (["exact", "--gamma", "1.5"], "gamma out of range"),
                   (["exact", "--horizon", "0", "--cassandra", "x.mdp"], "cassandra without horizon"),
                   (["exact", "--baseline", "nan"], "NaN baseline"),
                   (["exact", "--gamma", "-1"], "gamma -1 (not a 'not given' marker)"),
                   (["exact", "--horizon", "-5"], "negative horizon"),
                   (["exact", "--states", "3"], "garnet option without garnet"),
                   (["exact", "--env", "garnet", "--mdp", "x.json"], "two model sources")]:
    rc, out, err = run(*args)
    # The message names the offending option or field (the pinned error behaviour).
    named = any(a.startswith("--") and a in err for a in args) or "unknown command" in err or "nosuch" in err
    check(f"exit 2: {what}", rc == 2 and out == "" and err.strip() != "" and named, f"rc={rc} out={out[:100]} err={err[:200]}")

# --write-model round trip: the written JSON model gives bit-identical exact results.
model = os.path.join(tmp, "garnet.json")
rc, out1, err = run("exact", "--env", "garnet", "--seed", "3", "--json", "--write-model", model)
check("write-model exit 0", rc == 0, err)
rc, out2, err = run("exact", "--mdp", model, "--json")
a, b = json.loads(out1), json.loads(out2)
check("round trip value", a["value"] == b["value"], f'{a["value"]} vs {b["value"]}')
check("round trip gradient", a["gradient"] == b["gradient"])
check("round trip fisher", a["fisher"] == b["fisher"])

# No partial output: an error after --write-model is named leaves no file behind.
bad = os.path.join(tmp, "bad.json")
with open(bad, "w") as f:
    f.write('{"num_states": 1, "num_actions": 1, "transitions": [[[0.5]]], "rewards": [[0]],'
            ' "initial_distribution": [1], "gamma": 0.5, "horizon": 2}')
target = os.path.join(tmp, "should-not-exist.json")
rc, out, err = run("exact", "--mdp", bad, "--write-model", target)
check("bad row sum exit 2", rc == 2 and "transitions row sum[0][0]" in err and "0.5" in err, err)
check("no file written on error", not os.path.exists(target))

# Cassandra input gives the same numbers as the equivalent JSON model.
cass = os.path.join(tmp, "m.mdp")
with open(cass, "w") as f:
    f.write("discount: 0.9\nvalues: reward\nstates: 2\nactions: 2\nstart: 1 0\n"
            "T: 0 identity\nT: 1 : 0 : 1 1\nT: 1 : 1 : 0 1\nR: 1 : 0 : 1 1\nR: 1 : 1 : 0 -0.5\n")
js = os.path.join(tmp, "m.json")
with open(js, "w") as f:
    json.dump({"num_states": 2, "num_actions": 2,
               "transitions": [[[1, 0], [0, 1]], [[0, 1], [1, 0]]],
               "rewards": [[[0, 0], [0, 1]], [[0, 0], [-0.5, 0]]],
               "initial_distribution": [1, 0], "gamma": 0.9, "horizon": 5}, f)
rc, oc, err = run("exact", "--cassandra", cass, "--horizon", "5", "--json")
rc2, oj, err2 = run("exact", "--mdp", js, "--json")
check("cassandra runs", rc == 0 and rc2 == 0, err + err2)
if rc == 0 and rc2 == 0:
    check("cassandra == json", json.loads(oc)["value"] == json.loads(oj)["value"])
rc, out, err = run("exact", "--cassandra", cass)
check("cassandra needs --horizon", rc == 2 and "horizon" in err, err)

# A hostile model name reaches the terminal escaped (no escape sequences, no newlines).
hostile = os.path.join(tmp, "hostile.json")
with open(js) as f:
    m = json.load(f)
m["name"] = "evil\x1b[2J\nname<script>"
with open(hostile, "w") as f:
    json.dump(m, f)
rc, out, err = run("exact", "--mdp", hostile)
check("hostile name escaped", rc == 0 and "\x1b" not in out and "evil\\x1b[2J\\x0aname<script>" in out, out[:300])
rc, out, err = run("exact", "--mdp", hostile, "--json")
check("hostile name in JSON is escaped JSON", rc == 0 and json.loads(out)["model"]["name"] == m["name"])

# Precisions agree to double rounding on the default model.
vals = []
for prec in ["double", "long-double", "quad"]:
    rc, out, err = run("exact", "--env", "gridworld-unit", "--precision", prec, "--json", "--skip-variance")
    vals.append(json.loads(out)["value"] if rc == 0 else None)
# |V| <= 100 steps of |r| <= 1; the double DP error is <= H * S * A * u * |V| ~ 1e-11 relative.
check("precisions agree", None not in vals and abs(vals[0] - vals[2]) <= 1e-11 * max(1, abs(vals[2])), str(vals))

finish()
