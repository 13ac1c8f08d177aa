"""mdnpg experiments from the command line: files in DIR/experiments/ follow the pinned figure /
table format, one stdout line per experiment, identical files for 1 and 2 threads, and exit 2
with nothing written for invalid options.

Run as: python3 test_experiments_cli.py <path to mdnpg> <reference data dir>
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import check, finish, run  # noqa: E402

tmp = tempfile.mkdtemp(prefix="mdnpg-exp-")
tiny = ["--iterations", "3", "--seeds", "2", "--root-seed", "4"]


def load(d, name):
    with open(os.path.join(d, "experiments", name + ".json")) as f:
        return json.load(f)


d1, d2 = os.path.join(tmp, "a"), os.path.join(tmp, "b")
for name in ["single_agent", "generalization"]:
    rc1, out1, e1 = run("experiments", "--out", d1, "--only", name, *tiny)
    rc2, out2, e2 = run("experiments", "--out", d2, "--only", name, "--threads", "2", *tiny)
    check(f"{name}: exit 0", rc1 == 0 and rc2 == 0, e1 + e2)
    check(f"{name}: one summary line on stdout, same for 1 and 2 threads",
          len(out1.splitlines()) == 1 and out1.startswith(name) and out1 == out2, out1 + out2)
    check(f"{name}: nothing on stderr (not a terminal)", e1 == "" and e2 == "", e1 + e2)
    a, b = load(d1, name), load(d2, name)
    check(f"{name}: identical files for 1 and 2 threads", a == b)
    check(f"{name}: id and kind", a["id"] == name and a["kind"] in ("figure", "table"), str(a.get("id")))

fig = load(d1, "single_agent")
check("figure keys", all(k in fig for k in ["title", "x_label", "y_label", "log_x", "log_y", "series", "notes"]), str(fig.keys()))
names = [s["name"] for s in fig["series"]]
check("single agent: the four methods", names == ["momentum NPG", "momentum PG", "SRVR-NPG", "PPO"], str(names))
for s in fig["series"]:
    n = len(s["x"])
    check(f"series {s['name']}: lengths", n == 4 and len(s["mean"]) == len(s["lo"]) == len(s["hi"]) == n, str(n))
    check(f"series {s['name']}: lo <= mean <= hi", all(lo <= m <= hi for lo, m, hi in zip(s["lo"], s["mean"], s["hi"])))
    check(f"series {s['name']}: starts at V(theta^0), the same for all", s["mean"][0] == fig["series"][0]["mean"][0])
tab = load(d1, "generalization")
check("table: 9 rows of len(columns)", len(tab["rows"]) == 9 and all(len(r) == len(tab["columns"]) for r in tab["rows"]),
      str(tab["columns"]))
check("table: row names", [r[0] for r in tab["rows"]][5:] == ["MDNPG eta=0.0003", "MDNPG eta=0.001", "MDPGT", "PG with entropy"], str(tab["rows"]))
check("table: Sum = sum of the grid columns",
      all(abs(r[6] - sum(r[1:6])) <= 1e-9 * max(1.0, abs(r[6])) for r in tab["rows"]), str(tab["rows"][0]))

for args, what in [(["--size", "huge"], "unknown size"), (["--seeds", "0"], "zero seeds"), (["--threads", "0"], "zero threads"),
                   (["--only", "nosuch"], "unknown experiment"), (["--iterations", "0"], "zero iterations"),
                   (["--iterations", "x"], "non-numeric iterations")]:
    bad = os.path.join(tmp, "bad")
    rc, out, err = run("experiments", "--out", bad, *args)
    check(f"exit 2: {what}", rc == 2 and out == "" and err.strip() != "", f"rc={rc} err={err[:200]}")
    check(f"nothing written: {what}", not os.path.exists(bad))
    opt = args[0]
    check(f"message names the option: {what}", opt in err or "--" in err, err[:200])
rc, out, err = run("experiments")
check("exit 2 without --out", rc == 2 and "--out" in err, err[:200])

finish()
