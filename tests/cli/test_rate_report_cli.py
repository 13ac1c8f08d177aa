"""mdnpg rate and mdnpg report from the command line: the quick study writes rate.json/rate.csv
and one line per fit; an interrupted study resumes to identical bytes whatever the thread count;
invalid options exit 2 and write nothing; the report is self-contained and escapes hostile names.

Run as: python3 test_rate_report_cli.py <path to mdnpg> <reference data dir>
"""
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import check, finish, run  # noqa: E402

tmp = tempfile.mkdtemp(prefix="mdnpg-rate-")


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


study = os.path.join(tmp, "study")
rc, out, err = run("rate", "--out", study, "--quick", "--threads", "2")
check("quick rate study exits 0", rc == 0, err[:500])
check("rate.json and rate.csv written", all(os.path.exists(os.path.join(study, f)) for f in ("rate.json", "rate.csv")))
fit_lines = [l for l in out.splitlines() if " slope in " in l]
rate = json.loads(read(os.path.join(study, "rate.json")))
check("one printed line per fit", len(fit_lines) == len(rate["fits"]) > 0, out[:500])
NO_VERDICT = "no verdict (the claim is MDNPG's; slope and CI only)"
check("every MDNPG fit has a verdict, every baseline fit none (the claim is MDNPG's)",
      all(f["verdict"] in ("consistent", "inconclusive", "slower than claimed") if f["algorithm"] == "mdnpg"
          else f["verdict"] == NO_VERDICT for f in rate["fits"]),
      str([(f["algorithm"], f["verdict"]) for f in rate["fits"]]))
check("rate.json has the controls with known rates and a power analysis per nT fit",
      len(rate["controls"]["controls"]) == 2 and
      len(rate["controls"]["power"]) == sum(1 for f in rate["fits"] if f["kind"] == "nT") and
      all(isinstance(c["passed"], bool) and c["seeds_needed"] >= 2 for c in rate["controls"]["controls"]),
      str(rate.get("controls"))[:500])
check("quick study: all three algorithms on ring and complete",
      {c["algorithm"] for c in rate["cells"]} == {"mdnpg", "mdpgt", "decentralized-pg"}
      and {c["topology"] for c in rate["cells"]} == {"single", "ring", "complete"}, str(rate["study"]))
check("cells recorded", len(rate["cells"]) == len(read(os.path.join(study, "rate.csv")).splitlines()) - 1)
check("not a terminal: no progress display", "\r" not in err, repr(err[:200]))
first_json = read(os.path.join(study, "rate.json"), "rb")
first_csv = read(os.path.join(study, "rate.csv"), "rb")

# On a terminal (stderr a pty) the study shows its progress; the results do not change.
import pty  # noqa: E402
import subprocess  # noqa: E402
master, slave = pty.openpty()
p = subprocess.run([sys.argv[1], "rate", "--out", study, "--quick"], stdout=subprocess.PIPE, stderr=slave, timeout=600)
os.close(slave)
tty_err = b""
try:
    while True:
        chunk = os.read(master, 4096)
        if not chunk:
            break
        tty_err += chunk
except OSError:  # the pty is drained
    pass
os.close(master)
check("terminal: progress display", p.returncode == 0 and b"\rmdnpg rate: " in tty_err and b"cells (" in tty_err, repr(tty_err[:200]))
check("terminal run: same rate.json", read(os.path.join(study, "rate.json"), "rb") == first_json)

# Interrupt: remove some cells (as if killed before they finished), cut one short, leave a temp file.
cells = sorted(os.listdir(os.path.join(study, "cells")))
for name in cells[::7]:
    os.remove(os.path.join(study, "cells", name))
cut = os.path.join(study, "cells", cells[3])
text = read(cut)
with open(cut, "w") as f:
    f.write(text[: len(text) // 3])
with open(os.path.join(study, "cells", cells[5] + ".tmp.1.0"), "w") as f:
    f.write("{")
rc, out2, err2 = run("rate", "--out", study, "--quick", "--threads", "1")
check("resumed study exits 0", rc == 0, err2[:500])
check("resumed study read cells back", "read back" in out2 and f"({len(cells) - len(cells[::7]) - 1} read back)" in out2, out2[:300])
check("resume: rate.json identical bytes", read(os.path.join(study, "rate.json"), "rb") == first_json)
check("resume: rate.csv identical bytes", read(os.path.join(study, "rate.csv"), "rb") == first_csv)
check("the unreadable cell is reported", "recomputed" in err2, err2[:300])

# Invalid options: exit 2, message names the option and value, nothing written.
for args, what, needle in [(["--seeds", "0"], "seeds 0", "--seeds"), (["--c-eta", "-1"], "negative c_eta", "--c-eta"),
                           (["--algorithms", "mdnpg,nosuch"], "unknown algorithm", "nosuch"),
                           (["--agents", "0,2"], "n = 0", "--agents"),
                           (["--topologies", "hypercube", "--agents", "3"], "hypercube on 3", "--topologies"),
                           (["--iterations", "10,10"], "repeated T", "--iterations"),
                           (["--c-b", "nan"], "c_B nan", "--c-b"),
                           (["--schedule", "nosuch"], "unknown schedule", "--schedule"),
                           (["--schedule", "theorem", "--algorithms", "mdnpg,mdpgt"], "mdpgt with the theorem schedule",
                            "--algorithms")]:
    bad = os.path.join(tmp, "bad")
    rc, out, err = run("rate", "--out", bad, "--quick", *args)
    check(f"rate exit 2: {what}", rc == 2 and needle in err and not os.path.exists(bad), f"rc={rc} err={err[:300]}")
rc, out, err = run("rate", "--quick")
check("rate without --out: exit 2", rc == 2, err[:200])

# rate.json and rate.csv: both or neither. rate.csv a folder: the rename onto it would fail after
# rate.json was in place; the command must refuse before either is written (exit 2, naming it).
both = os.path.join(tmp, "both")
os.makedirs(os.path.join(both, "rate.csv"))
rc, out, err = run("rate", "--out", both, "--quick", "--threads", "2")
check("unwritable rate.csv: exit 2, named, and no rate.json",
      rc == 2 and "rate.csv" in err and not os.path.exists(os.path.join(both, "rate.json"))
      and not any(".tmp." in f for f in os.listdir(both)), f"rc={rc} err={err[:300]} files={os.listdir(both)}")

# The theorem schedule: mdnpg only by default, the conditions recorded per cell and summarised.
th = os.path.join(tmp, "theorem")
rc, out, err = run("rate", "--out", th, "--quick", "--schedule", "theorem", "--threads", "2")
check("theorem schedule exits 0", rc == 0, err[:500])
threp = json.loads(read(os.path.join(th, "rate.json"))) if rc == 0 else {"cells": [], "theorem": {}}
check("theorem schedule: mdnpg only", {c["algorithm"] for c in threp["cells"]} == {"mdnpg"}, str(threp["cells"][:1]))
check("theorem schedule: conditions per cell", all("theorem" in c and "eta_max" in c["theorem"] for c in threp["cells"]))
n_hold = sum(c["theorem"]["conditions_hold"] for c in threp["cells"])
check("theorem schedule: summary printed and recorded",
      f"the Theorem's conditions hold in {n_hold} of {len(threp['cells'])} cells" in out
      and threp["theorem"].get("conditions_hold") == n_hold, out[-400:])

# The report: rate.json + a check.json and a generic figure with a hostile name.
hostile = "</script><script>alert(1)</script>\"; system(\"rm\")"
os.makedirs(os.path.join(study, "experiments"))
with open(os.path.join(study, "check.json"), "w") as f:
    json.dump({"statements": [{"label": hostile, "kind": "inequality", "verdict": "holds", "worst_ratio": 0.25,
                               "worst": {"witness": hostile}}], "summary": {}}, f)
with open(os.path.join(study, "experiments", "curves.json"), "w") as f:
    json.dump({"kind": "figure", "id": hostile, "title": hostile, "x_label": "t", "y_label": "V",
               "series": [{"name": hostile, "x": [0, 1, 2], "mean": [0, 1, 2], "lo": [-1, 0, 1], "hi": [1, 2, 3]}]}, f)
if os.path.isdir(th):  # the theorem-schedule study as DIR/rate-theorem/ (as mdnpg verify writes it)
    shutil.copytree(th, os.path.join(study, "rate-theorem"))
rep = os.path.join(tmp, "report")
rc, out, err = run("report", "--in", study, "--out", rep)
check("report exits 0", rc == 0 and "warning" not in err, err[:500])
html = read(os.path.join(rep, "report.html")) if rc == 0 else ""
check("report.html has no external URL", "http://" not in html and "https://" not in html)
check("report.html escapes hostile strings", "<script" not in html and "&lt;/script&gt;" in html)
check("report.md written", os.path.exists(os.path.join(rep, "report.md")))
figs = sorted(os.listdir(os.path.join(rep, "figures"))) if rc == 0 else []
check("rate and speedup figures in every format",
      all(f"{s}.{e}" in figs for s in ("rate_ring", "speedup_ring", "rate_complete", "speedup_complete") for e in ("svg", "png", "pdf", "dat", "gp")), str(figs))
md = read(os.path.join(rep, "report.md")) if rc == 0 else ""
check("theorem section: own heading, figures apart from the practical ones",
      "Theorem's own constants" in md and all(f"theorem_rate_ring.{e}" in figs for e in ("svg", "dat")), str(figs))
check("theorem section states the count from the cells",
      f"hold in {n_hold} of {len(threp['cells'])} cells" in md.replace("\\", ""), md[:2000])
check("no file outside figures/ from a hostile id", all("/" not in f and "<" not in f for f in figs))
check("PNG signature", read(os.path.join(rep, "figures", "rate_ring.png"), "rb")[:8] == b"\x89PNG\r\n\x1a\n" if rc == 0 else False)

for args, what in [(["--in", os.path.join(tmp, "nosuch"), "--out", os.path.join(tmp, "r2")], "missing input folder"),
                   (["--in", tmp + "/empty-in", "--out", os.path.join(tmp, "r2")], "no results file")]:
    os.makedirs(tmp + "/empty-in", exist_ok=True)
    rc, out, err = run("report", *args)
    check(f"report exit 2: {what}", rc == 2 and not os.path.exists(os.path.join(tmp, "r2")), f"rc={rc} err={err[:300]}")
with open(os.path.join(study, "experiments", "broken.json"), "w") as f:
    json.dump({"kind": "figure", "id": "b", "series": [{"name": "s", "x": [1, 2], "mean": [1]}]}, f)
rc, out, err = run("report", "--in", study, "--out", os.path.join(tmp, "r3"))
check("report exit 2 on a malformed figure, naming file and field",
      rc == 2 and "broken.json" in err and "/series/0" in err and not os.path.exists(os.path.join(tmp, "r3")), err[:300])

os.remove(os.path.join(study, "experiments", "broken.json"))

# rate.json is validated as a document (reports::RateDocument): a missing field stops the report,
# naming the file and the JSON pointer; the untouched file (control) is accepted.
good_rate = read(os.path.join(study, "rate.json"))
broken = json.loads(good_rate)
del broken["cells"][3]["measured"]
with open(os.path.join(study, "rate.json"), "w") as f:
    json.dump(broken, f)
rc, out, err = run("report", "--in", study, "--out", os.path.join(tmp, "r4"))
check("report exit 2 on a rate.json cell without measured, naming file and field",
      rc == 2 and "rate.json" in err and "/cells/3/measured" in err and not os.path.exists(os.path.join(tmp, "r4")), err[:300])
with open(os.path.join(study, "rate.json"), "w") as f:
    f.write(good_rate)
rc, out, err = run("report", "--in", study, "--out", os.path.join(tmp, "r5"))
check("report accepts the restored rate.json", rc == 0, err[:300])

shutil.rmtree(tmp)
finish()
