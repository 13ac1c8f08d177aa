"""mdnpg check: the statement list, one line per statement, JSON and CSV outputs that agree with
the text, reproducibility, and invalid input (exit 2, nothing written)."""
import csv
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from cli_harness import check, finish, run  # noqa: E402

rc, out, err = run("check", "--list")
labels = [line.split("\t")[0] for line in out.splitlines()]
check("--list exit 0", rc == 0, err)
check("--list has the paper's statements", {"key eq", "eqErrorX", "main result", "corollary"} <= set(labels), out[:500])
check("labels unique", len(labels) == len(set(labels)), out)

with tempfile.TemporaryDirectory() as d:
    j1, c1, j2 = (os.path.join(d, f) for f in ("a.json", "a.csv", "b.json"))
    rc, out, err = run("check", "--suite", "quick", "--json", j1, "--csv", c1)
    check("quick suite exit 0 (failing statements are findings)", rc == 0, err[-500:])
    all_lines = out.splitlines()
    at = next((k for k, x in enumerate(all_lines) if x.startswith("summary: ")), None)
    lines = all_lines[:at] if at is not None else all_lines
    check("one line per statement, then the summary", at is not None and len(lines) == len(labels),
          f"{len(lines)} lines vs {len(labels)} labels")
    check("summary counts claims separately", "claims of the paper" in out and "could not be computed" in out, out[-500:])
    roles = {"claim", "condition", "informative"}
    doc = json.load(open(j1))
    rows = list(csv.DictReader(open(c1)))
    check("JSON has every statement", [s["label"] for s in doc["statements"]] == labels)
    check("every statement has a role", all(s["role"] in roles for s in doc["statements"]))
    check("CSV has every statement", [r["label"] for r in rows] == labels)
    verdicts = {"holds", "tight", "vacuous", "fails", "not applicable"}
    check("every verdict computed", all(s["verdict"] in verdicts for s in doc["statements"]),
          [s for s in doc["statements"] if s["verdict"] not in verdicts][:2])
    check("JSON and CSV agree", all(s["verdict"] == r["verdict"] for s, r in zip(doc["statements"], rows)))
    check("every statement names a rerun command",
          all(s["rerun"].startswith("mdnpg check --suite quick --seed 0 --only ") for s in doc["statements"]))
    check("constants recorded per run, global and path-local",
          doc["constants"] and all([f["form"] for f in c["forms"]] == ["global", "path-local"] for c in doc["constants"]))
    rc, _, err = run("check", "--suite", "quick", "--json", j2)
    check("reproducible: identical JSON for the same seed", rc == 0 and open(j1).read() == open(j2).read(), err)
    rc, out, err = run("check", "--suite", "quick", "--only", "key eq")
    check("--only runs one statement", rc == 0 and out.splitlines()[0].startswith("key eq") and out.splitlines()[1].startswith("summary: "), out)

    bad = os.path.join(d, "bad.json")
    for args, what in [(["--suite", "huge"], "--suite"), (["--only", "no such\x1b[2J label"], "--only"),
                       (["--seed", "-3"], "--seed"), (["--seed", "99999999999999999999999"], "--seed")]:
        rc, out, err = run("check", *args, "--json", bad)
        check(f"exit 2: {what}", rc == 2 and out == "" and what in err and not os.path.exists(bad), f"rc={rc} err={err[:300]}")
    okj = os.path.join(d, "ok.json")
    rc, out, err = run("check", "--suite", "quick", "--only", "key eq", "--json", okj, "--csv", os.path.join(d, "no", "such", "x.csv"))
    check("unwritable --csv: exit 2, and the JSON is not written either", rc == 2 and not os.path.exists(okj) and "x.csv" in err,
          f"rc={rc} {err[:200]}")
    rc, out, err = run("check", "--only", "x\x1b[2Jy")
    check("hostile --only value escaped on stderr", rc == 2 and "\x1b" not in err and "\\x1b" in err, err)
finish()
