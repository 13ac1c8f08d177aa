"""Shared harness of the CLI tests (not a test itself: ctest runs only test_*.py).

run(*args) runs the program given as argv[1]; check(name, cond, detail) counts a result;
finish() prints the closing line 'N passed, M failed' and exits non-zero on any failure.
"""
import subprocess
import sys

MDNPG = sys.argv[1]
_counts = {"passed": 0, "failed": 0}


def run(*args, timeout=600):
    p = subprocess.run([MDNPG, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def check(name, cond, detail=""):
    if cond:
        _counts["passed"] += 1
    else:
        _counts["failed"] += 1
        print(f"FAIL {name}: {detail}")


def finish():
    print(f"{_counts['passed']} passed, {_counts['failed']} failed")
    sys.exit(1 if _counts["failed"] else 0)
