"""The MPI backend (lib/MPI.md): `mpirun -n K mdnpg run|rate|experiments` gives the bytes of one
process. Registered by tests/cli/CMakeLists.txt only when the build found MPI:
    python3 mpi_cli.py <mdnpg> <mpiexec> [--reduced]
--reduced (the sanitizer build, where every run is about ten times slower): fewer methods and
cells, every kind of comparison and refusal kept.

Evidence, not a self-comparison: the serial run uses InProcessCommunicator (every agent in one
process, no message), the K-process run the MPI communicator (agents in blocks over the ranks,
the mixing step by neighbourhood collectives, records from gathered columns). The records must
agree bit for bit (JSON numbers printed with 17 significant digits, CSV rows), for every
decentralized method, for K = 2, 3, 4 (K = 4 > n = 3 leaves a rank without an agent), on graphs
whose blocks need messages both ways. Negative controls: the same comparison of the serial run
against a run with another seed must fail, and so must the directory comparison of two rate
studies with different root seeds; a corrupted mix is caught by the unit tests of
mix_local_columns (tests/lib/communicator_test.cpp).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from cli_harness import MDNPG, check, files_under, finish, run  # noqa: E402

MPIEXEC = sys.argv[2]
REDUCED = "--reduced" in sys.argv[3:]
LAUNCH = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"]


def mpirun(k, *args, timeout=600):
    p = subprocess.run([*LAUNCH, "-n", str(k), MDNPG, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def load(path):
    with open(path) as f:
        return json.load(f)


def rows(path):
    with open(path) as f:
        return f.read().splitlines()[1:]  # line 1: the configuration (its "ranks" differs)


def same_run(a_json, b_json, a_csv, b_csv):
    """Records, status and CSV rows identical; configurations equal but for "ranks"."""
    a, b = load(a_json), load(b_json)
    ca = {k: v for k, v in a["config"].items() if k != "ranks"}
    cb = {k: v for k, v in b["config"].items() if k != "ranks"}
    return a["records"] == b["records"] and a["status"] == b["status"] and ca == cb and rows(a_csv) == rows(b_csv)


work = tempfile.mkdtemp(prefix="mdnpg-mpi-")
try:
    os.chdir(work)
    cases = [
        ("mdnpg", []),
        ("mdnpg", ["--sampled-fisher", "--threads", "2", "--exact-every", "3"]),
        ("mdpgt", ["--env", "coop-nav", "--topology", "complete"]),
        ("exact-npg", ["--env", "garnet-multitask", "--agents", "7", "--topology", "star"]),
        ("exact-gt", []),
        ("noisy-npg", ["--noise-sigma", "0.5"]),
        ("entropy-pg", ["--env", "garnet-multitask", "--agents", "6"]),
        ("value-propagation", ["--threads", "2"]),
    ]
    if REDUCED:
        cases = [cases[0], cases[6], cases[7]]
    for algo, extra in cases:
        base = ["run", "--algorithm", algo, "--iterations", "12", *extra]
        rc, _, err = run(*base, "--json", "s.json", "--csv", "s.csv")
        check(f"serial {algo} {extra} exits 0", rc == 0, err[-400:])
        ks = (2, 3, 4) if algo in ("mdnpg", "mdpgt") else (3,)
        for k in ks:
            rc, out, err = mpirun(k, *base, "--json", "m.json", "--csv", "m.csv")
            check(f"mpirun -n {k} {algo} {extra} exits 0", rc == 0, err[-400:])
            if rc != 0:
                continue
            check(f"mpirun -n {k} {algo} {extra}: records identical to one process",
                  same_run("s.json", "m.json", "s.csv", "m.csv"))
            check(f"mpirun -n {k} {algo}: config ranks = {k}", load("m.json")["config"]["ranks"] == k)
            check(f"mpirun -n {k} {algo}: one process prints (one header)", out.count("# mdnpg run") == 1, out[:300])
    check("one process: config ranks = 1", load("s.json")["config"]["ranks"] == 1)

    # Negative control of the comparison: another seed must differ.
    rc, _, _ = run("run", "--iterations", "12", "--json", "s.json", "--csv", "s.csv")
    rc2, _, _ = run("run", "--iterations", "12", "--seed", "1", "--json", "o.json", "--csv", "o.csv")
    check("control: the comparison tells two seeds apart",
          rc == 0 and rc2 == 0 and not same_run("s.json", "o.json", "s.csv", "o.csv"))

    # A summary trace is written once, by rank 0, with the serial run's records.
    rc, _, err = run("run", "--iterations", "6", "--trace", "s.trace")
    rc2, _, err2 = mpirun(2, "run", "--iterations", "6", "--trace", "m.trace")
    check("summary trace under mpirun exits 0", rc == 0 and rc2 == 0, err2[-300:])
    if rc == 0 and rc2 == 0:
        run("trace", "s.trace", "--json", "st.json")
        run("trace", "m.trace", "--json", "mt.json")
        a, b = load("st.json"), load("mt.json")
        check("summary trace: every row identical, the config differs only in ranks",
              a["rows"] == b["rows"] and len(a["rows"]) == 7 and b["config"]["ranks"] == 2
              and {k: v for k, v in a["config"].items() if k != "ranks"}
              == {k: v for k, v in b["config"].items() if k != "ranks"}, f"{len(a['rows'])} rows")

    # Refusals: exit 2, one message, nothing written.
    for args, what in [
        (["run", "--algorithm", "centralized-pg", "--iterations", "3", "--json", "x.json"], "centralized-pg"),
        (["run", "--env", "gridworld", "--algorithm", "ppo", "--iterations", "3", "--json", "x.json"], "ppo"),
        (["run", "--iterations", "3", "--trace", "x.trace", "--trace-level", "full"], "--trace-level"),
        (["check", "--suite", "quick", "--json", "x.json"], "mdnpg check"),
        (["graph", "--topology", "ring", "--agents", "5"], "mdnpg graph"),
    ]:
        rc, _, err = mpirun(2, *args)
        check(f"mpirun -n 2 {' '.join(args[:3])}: exit 2", rc == 2, f"rc {rc}: {err[-300:]}")
        check(f"mpirun -n 2 {' '.join(args[:3])}: names {what}", what in err, err[-300:])
        check(f"mpirun -n 2 {' '.join(args[:3])}: one message", err.count("error:") == 1, err[-500:])
        check(f"mpirun -n 2 {' '.join(args[:3])}: nothing written",
              not os.path.exists("x.json") and not os.path.exists("x.trace"))

    # An error found by rank 0 alone, after the others entered a collective, ends every process
    # (no hang): a trace rank 0 cannot create, an --out that is a file.
    with open("a-file", "w") as f:
        f.write("x")
    for args, what in [
        (["run", "--iterations", "30", "--trace", "no-such-dir/x.trace"], "no-such-dir"),
        (["experiments", "--iterations", "3", "--seeds", "1", "--only", "multitask_ring", "--out", "a-file"],
         "--out"),
    ]:
        try:
            rc, _, err = mpirun(2, *args, timeout=120)
        except subprocess.TimeoutExpired:
            rc, err = None, "timed out: a process waits in a collective"
        check(f"mpirun -n 2 {args[0]} failing on rank 0 alone: exit 2, no hang", rc == 2, f"rc {rc}: {err[-300:]}")
        check(f"mpirun -n 2 {args[0]} failing on rank 0 alone: names {what}", what in err, err[-300:])

    # The rate sweep over 3 processes: the bytes of one process; resumed over 2 after a partial loss.
    rate = ["rate", "--quick", "--threads", "1", "--seeds", "2"] + (["--algorithms", "mdnpg"] if REDUCED else [])
    rc, out_s, err = run(*rate, "--out", "rs")
    rc2, out_m, err2 = mpirun(3, *rate, "--out", "rm")
    check("rate serial and mpirun -n 3 exit 0", rc == 0 and rc2 == 0, (err + err2)[-400:])
    check("rate over 3 processes: every file byte-identical", files_under("rs") == files_under("rm"),
          sorted(set(files_under("rs")) ^ set(files_under("rm")))[:5])
    check("rate over 3 processes: the same stdout", out_s == out_m)
    cells = sorted(os.listdir("rm/cells"))
    for c in cells[: len(cells) // 3]:
        os.remove(os.path.join("rm/cells", c))
    rc, out_r, err = mpirun(2, *rate, "--out", "rm")
    check("rate resumed over 2 processes exits 0", rc == 0, err[-300:])
    check("rate resumed: byte-identical", files_under("rs") == files_under("rm"))
    check("rate resumed: the kept cells were read back",
          f"({len(cells) - len(cells) // 3} read back)" in out_r, out_r[:200])
    rc, _, _ = run(*rate, "--out", "ro", "--root-seed", "1")
    check("control: two root seeds give different studies", rc == 0 and files_under("rs") != files_under("ro"))

    # The experiments over 3 processes: the same documents.
    exp = ["experiments", "--iterations", "8", "--seeds", "2", "--only", "multitask_ring"]
    rc, out_s, err = run(*exp, "--out", "es")
    rc2, out_m, err2 = mpirun(3, *exp, "--out", "em")
    check("experiments serial and mpirun -n 3 exit 0", rc == 0 and rc2 == 0, (err + err2)[-400:])
    check("experiments over 3 processes: byte-identical", files_under("es") == files_under("em") and len(files_under("es")) >= 2)
    check("experiments over 3 processes: the same stdout", out_s == out_m)
finally:
    os.chdir("/")
    shutil.rmtree(work, ignore_errors=True)
finish()
