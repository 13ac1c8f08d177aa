"""Crash safety: a rate study killed with SIGKILL at several points (after 1, 4 and 8 of its 12
cells were written, each kill in the same folder) resumes to rate.json and rate.csv byte-identical
to an uninterrupted study; a run killed while writing its trace leaves a trace that reads back as
complete up to a marked iteration (exit 0, "interrupted" on stderr).

Run as: python3 test_kill_resume.py <path to mdnpg> <reference data dir>
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import MDNPG, check, finish, run  # noqa: E402

tmp = tempfile.mkdtemp(prefix="mdnpg-kill-")
STUDY = ["rate", "--agents", "1,2,4", "--iterations", "1000,3162", "--seeds", "2", "--algorithms", "mdnpg",
         "--topologies", "ring", "--threads", "1"]


def read(path):
    with open(path, "rb") as f:
        return f.read()


def cells(folder):
    d = os.path.join(folder, "cells")
    return len([f for f in os.listdir(d) if f.endswith(".json")]) if os.path.isdir(d) else 0


def kill_after(args, done, timeout=600):
    """Starts mdnpg with args, SIGKILLs it once done() holds; True if it was killed before finishing."""
    p = subprocess.Popen([MDNPG, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    start = time.time()
    while p.poll() is None and time.time() - start < timeout:
        if done():
            p.send_signal(signal.SIGKILL)
            p.wait()
            return True
        time.sleep(0.002)
    p.wait()
    return False


ref = os.path.join(tmp, "reference")
rc, _, err = run(*STUDY, "--out", ref)
check("uninterrupted study exits 0", rc == 0, err[:300])
total = cells(ref)
check("the study has 12 cells", total == 12, str(total))

resumed = os.path.join(tmp, "resumed")
killed = [kill_after([*STUDY, "--out", resumed], lambda k=k: cells(resumed) >= k) for k in (1, 4, 8)]
check("killed at three points before finishing", all(killed), str(killed))
left = cells(resumed)
check("each kill kept the finished cells", 8 <= left < total, str(left))
check("no results file before the study finished", not os.path.exists(os.path.join(resumed, "rate.json")))
rc, out, err = run(*STUDY, "--out", resumed)
check("resumed study exits 0 and reads the kept cells back", rc == 0 and f"({left} read back)" in out, out[:300] + err[:300])
for name in ("rate.json", "rate.csv"):
    a, b = os.path.join(ref, name), os.path.join(resumed, name)
    check(f"resumed {name} byte-identical", os.path.exists(b) and read(a) == read(b))

# A run killed while it writes its trace: complete up to a marked iteration.
trace = os.path.join(tmp, "killed.trace")
was_killed = kill_after(["run", "--iterations", "3000", "--trace", trace],
                        lambda: os.path.exists(trace) and os.path.getsize(trace) > 20000)
rc, out, err = run("trace", trace, "--csv", os.path.join(tmp, "killed.csv"))
csv = read(os.path.join(tmp, "killed.csv")).decode() if rc == 0 else ""
check("killed run's trace reads back as interrupted", was_killed and rc == 0 and "interrupted" in err and
      "INCOMPLETE: interrupted after iteration" in csv, err[:300])
rows = [l for l in csv.splitlines()[2:] if l]
check("its rows are the iterations 0..last, in order", len(rows) > 10 and
      [int(l.split(",")[0]) for l in rows] == list(range(len(rows))), str(len(rows)))

finish()
