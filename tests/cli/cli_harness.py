"""Shared harness of the CLI tests (not a test itself: ctest runs only test_*.py).

run(*args) runs the program given as argv[1]; check(name, cond, detail) counts a result;
finish() prints the closing line 'N passed, M failed' and exits non-zero on any failure.
"""
import os
import subprocess
import sys

MDNPG = sys.argv[1]
_counts = {"passed": 0, "failed": 0}


def run(*args, timeout=600):
    p = subprocess.run([MDNPG, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def files_under(root):
    """{path relative to root, with '/': contents (bytes)} of every file below root."""
    out = {}
    for base, _, files in os.walk(root):
        for f in files:
            p = os.path.join(base, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, root).replace(os.sep, "/")] = fh.read()
    return out


def check(name, cond, detail=""):
    if cond:
        _counts["passed"] += 1
    else:
        _counts["failed"] += 1
        print(f"FAIL {name}: {detail}")


def finish():
    print(f"{_counts['passed']} passed, {_counts['failed']} failed")
    sys.exit(1 if _counts["failed"] else 0)
