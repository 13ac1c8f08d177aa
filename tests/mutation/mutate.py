#!/usr/bin/env python3
"""Mutation testing of our own (tests/mutation/README.md).

  mutate.py generate            write tests/mutation/mutations.tsv: two single-line corruptions per
                                source file of tabular/, lib/ and proofs_checks/ (a flipped
                                comparison, a dropped or swapped sign, a wrong constant, min for max,
                                || for &&, a negated branch), chosen deterministically from the file
  mutate.py relocate            after an edit: move each mutation to the line that now holds its text
  mutate.py run [--only RE] [--ids A,B] [--skip-done] [--limit K] [--scratch DIR] [--timeout S]
                                copy the working tree to a scratch folder, build it once, then for
                                each mutation: apply it, rebuild, run the unit and property tests and
                                `mdnpg check --suite quick`, restore the file; a mutation is killed
                                when the build's tests fail or a line of the quick check changes, stillborn
                                when it does not compile, survived otherwise. Writes
                                tests/mutation/LAST_RESULT.md in the repository.

The mutations live in the list, so a survivor can be triaged there: its line in
tests/mutation/equivalent.tsv (id and the reason it is equivalent) marks it equivalent; otherwise a
test must be added that kills it.
"""
import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
HERE = os.path.join(ROOT, "tests", "mutation")
LIST = os.path.join(HERE, "mutations.tsv")
EQUIVALENT = os.path.join(HERE, "equivalent.tsv")
DIRS = ("tabular/src", "tabular/include/mdnpg/tabular/detail", "lib/src", "proofs_checks/src")

# (rule name, pattern, replacement): applied to the first match on a code line.
RULES = [
    ("le->lt", re.compile(r"(?<![<>=!])<=(?!=)"), "<"),
    ("lt->le", re.compile(r"(?<=[\w)\]]) < (?=[\w(])"), " <= "),
    ("ge->gt", re.compile(r"(?<![<>=!])>=(?!=)"), ">"),
    ("plus->minus", re.compile(r"(?<=[\w)\]]) \+ (?=[\w(])"), " - "),
    ("minus->plus", re.compile(r"(?<=[\w)\]]) - (?=[\w(])"), " + "),
    ("times->div", re.compile(r"(?<=[\w)\]]) \* (?=[\w(])"), " / "),
    ("max->min", re.compile(r"std::max\("), "std::min("),
    ("min->max", re.compile(r"std::min\("), "std::max("),
    ("and->or", re.compile(r" && "), " || "),
    ("or->and", re.compile(r" \|\| "), " && "),
    ("2->3", re.compile(r"(?<![\w.])2\.0(?![\w.])"), "3.0"),
    ("half->quarter", re.compile(r"(?<![\w.])0\.5(?![\w.])"), "0.25"),
    ("true->false", re.compile(r"return true;"), "return false;"),
    ("++->--", re.compile(r"\+\+(?=\w)"), "--"),
]
SKIP = re.compile(r'^\s*(//|#|\*|/\*)|"|\bthrow\b|\bstatic_assert\b|\bfor \(|\bassert\(')


def sources():
    for d in DIRS:
        base = os.path.join(ROOT, d)
        for dirpath, _, files in os.walk(base):
            for f in sorted(files):
                if f.endswith((".cpp", ".hpp")):
                    yield os.path.relpath(os.path.join(dirpath, f), ROOT)


def candidates(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as fh:
        lines = fh.read().split("\n")
    out = []
    for k, line in enumerate(lines):
        code = line.split("//")[0]
        if not code.strip() or SKIP.search(code):
            continue
        for name, pat, rep in RULES:
            if pat.search(code):
                mutated = pat.sub(rep, code, count=1) + line[len(code):]
                if mutated != line:
                    out.append((k + 1, name, line, mutated))
                    break
    return out


def generate(per_file=2):
    rows = []
    for path in sources():
        cands = candidates(path)
        if not cands:
            continue
        # Spread over the file and prefer distinct rules: the candidates at 1/3 and 2/3 of the file.
        picks = []
        for frac in [(i + 1) / (per_file + 1) for i in range(per_file)]:
            c = cands[min(len(cands) - 1, int(frac * len(cands)))]
            if c not in picks:
                picks.append(c)
        for line_no, rule, orig, mutated in picks:
            mid = hashlib.sha256(f"{path}:{line_no}:{orig}".encode()).hexdigest()[:8]
            rows.append((mid, path, str(line_no), rule, orig.strip(), mutated.strip()))
    with open(LIST, "w", encoding="utf-8") as fh:
        fh.write("id\tfile\tline\trule\toriginal\tmutated\n")
        for r in rows:
            fh.write("\t".join(r) + "\n")
    print(f"wrote {LIST}: {len(rows)} mutations over {len({r[1] for r in rows})} files")


def relocate():
    """Follow each mutation's line after an edit: where its line number no longer holds its
    original text but exactly one line of the file does, move it there (new id, as generate would
    give it); mutations whose text is gone are listed (rerun generate for their file)."""
    with open(LIST, encoding="utf-8") as fh:
        header, *rows = [l.rstrip("\n") for l in fh]
    out, moved, gone = [header], 0, []
    for line in rows:
        if not line:
            continue
        mid, path, line_no, rule, orig, mutated = line.split("\t")
        with open(os.path.join(ROOT, path), encoding="utf-8") as fh:
            src = [l.strip() for l in fh.read().split("\n")]
        i = int(line_no) - 1
        if i < len(src) and src[i] == orig:
            out.append(line)
            continue
        hits = [k for k, l in enumerate(src) if l == orig]
        if not hits:  # moved to another source file of the list's folders?
            found = []
            for rel in sources():
                with open(os.path.join(ROOT, rel), encoding="utf-8") as fh:
                    found += [(rel, k) for k, l in enumerate(x.strip() for x in fh.read().split("\n")) if l == orig]
            if len(found) == 1:
                path, hits = found[0][0], [found[0][1]]
        if not hits:
            gone.append(f"{mid} {path}:{line_no}")
            out.append(line)
            continue
        k = min(hits, key=lambda h: abs(h - i)) + 1  # several: the one nearest its old line
        new_id = hashlib.sha256(f"{path}:{k}:{orig}".encode()).hexdigest()[:8]
        out.append("\t".join([new_id, path, str(k), rule, orig, mutated]))
        moved += 1
    with open(LIST, "w", encoding="utf-8") as fh:
        fh.write("\n".join(out) + "\n")
    print(f"relocated {moved} mutations; {len(gone)} whose line is gone: {', '.join(gone) or 'none'}")


def read_list():
    with open(LIST, encoding="utf-8") as fh:
        rows = [l.rstrip("\n").split("\t") for l in fh][1:]
    return [dict(zip(("id", "file", "line", "rule", "original", "mutated"), r)) for r in rows if r]


def read_equivalent():
    if not os.path.exists(EQUIVALENT):
        return {}
    with open(EQUIVALENT, encoding="utf-8") as fh:
        return {l.split("\t")[0]: l.rstrip("\n").split("\t", 1)[1] for l in fh if l.strip() and not l.startswith("id\t")}


def done_ids():
    """The ids with a recorded outcome in any LAST_RESULT*.md of this folder."""
    ids = set()
    for f in os.listdir(HERE):
        if f.startswith("LAST_RESULT") and f.endswith(".md"):
            with open(os.path.join(HERE, f), encoding="utf-8") as fh:
                for line in fh:
                    m = re.match(r"\| ([0-9a-f]{8}) \|", line)
                    if m:
                        ids.add(m.group(1))
    return ids


def sh(cmd, cwd, timeout):
    try:
        p = subprocess.run(cmd, cwd=cwd, shell=True, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired:
        return -9, "timeout"


def verdicts(text):
    """The check's statement lines (label, verdict, worst ratio, sensitivity, counts): a mutation
    that changes any of them is noticed (the golden manifest of the full suite pins them too)."""
    return [l for l in text.splitlines() if l and not l.startswith(("summary", " "))]


# The unit and property tests, then the golden manifest of the main job's quick outputs (it pins
# every number of check.json, rate.json and the report, tolerances included).
# --stop-on-failure: a killed mutant needs one failing test, not the whole list (a survivor still
# runs everything, so its verdict is unchanged).
TESTS = ("ctest --preset release -L 'unit|property' --output-on-failure --stop-on-failure -j2 && "
         "ctest --preset release -R '^cli[.]test_golden_outputs$' --output-on-failure")
CHECK = "build/bin/mdnpg check --suite quick"


def refresh(src):
    """Copy every file of the tree whose bytes differ from the scratch copy's, with a new mtime
    (shutil.copy, not copy2: an old mtime would leave the scratch build's objects current)."""
    for dirpath, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if d != ".git" and not d.startswith("build")]
        for f in files:
            a = os.path.join(dirpath, f)
            b = os.path.join(src, os.path.relpath(a, ROOT))
            with open(a, "rb") as fa:
                data = fa.read()
            if os.path.exists(b):
                with open(b, "rb") as fb:
                    if fb.read() == data:
                        continue
            os.makedirs(os.path.dirname(b), exist_ok=True)
            shutil.copy(a, b)


def run(args):
    scratch = os.path.abspath(args.scratch)
    src = os.path.join(scratch, "src")
    if not os.path.isdir(os.path.join(src, "build")):
        shutil.rmtree(src, ignore_errors=True)
        shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns("build", "build-*", ".git"))
        rc, out = sh("cmake --preset release && cmake --build --preset release", src, 7200)
        if rc != 0:
            sys.exit("baseline build failed:\n" + out[-3000:])
    else:  # refresh an existing scratch copy (sources, tests, data) and rebuild what changed
        refresh(src)
        rc, out = sh("cmake --build --preset release", src, 7200)
        if rc != 0:
            sys.exit("the refreshed scratch copy does not build:\n" + out[-3000:])
    rc, base_tests = sh(TESTS, src, args.timeout)
    if rc != 0:
        sys.exit("the unmutated tests fail:\n" + base_tests[-3000:])
    _, base_check = sh(CHECK, src, args.timeout)
    base = verdicts(base_check)
    rows = read_list()
    if args.only:
        rows = [r for r in rows if re.search(args.only, r["file"])]
    if args.ids:
        wanted = set(args.ids.split(","))
        rows = [r for r in rows if r["id"] in wanted]
    if args.skip_done:
        done = done_ids()
        rows = [r for r in rows if r["id"] not in done]
    rows = rows[: args.limit] if args.limit else rows
    equivalent = read_equivalent()
    results = []
    for k, r in enumerate(rows):
        path = os.path.join(src, r["file"])
        with open(path, encoding="utf-8") as fh:
            original = fh.read()
        lines = original.split("\n")
        i = int(r["line"]) - 1
        if i >= len(lines) or lines[i].strip() != r["original"]:
            results.append((r, "stale", "the line changed since generate"))
            continue
        indent = lines[i][: len(lines[i]) - len(lines[i].lstrip())]
        lines[i] = indent + r["mutated"]
        t0 = time.time()
        try:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write("\n".join(lines))
            rc, out = sh("cmake --build --preset release", src, args.timeout)
            if rc != 0:
                status, why = "stillborn", "does not compile"
            else:
                rc, out = sh(TESTS, src, args.timeout)
                tail = out.split("The following tests FAILED:", 1)[-1] if "tests FAILED" in out else ""
                failed = re.findall(r"\d+ - (\S+) \(Failed|\d+ - (\S+) \(SEGFAULT|\d+ - (\S+) \(Subprocess", tail)
                failed = [next(x for x in f if x) for f in failed]
                if rc != 0:
                    status, why = "killed", "tests: " + ", ".join(failed[:4]) if failed else "tests failed (" + str(rc) + ")"
                else:
                    _, chk = sh(CHECK, src, args.timeout)
                    changed = [a for a, b in zip(base, verdicts(chk)) if a != b]
                    if changed or len(verdicts(chk)) != len(base):
                        status, why = "killed", "quick check lines: " + "; ".join(c.split("  ")[0] for c in changed[:3])
                    elif r["id"] in equivalent:
                        status, why = "equivalent", equivalent[r["id"]]
                    else:
                        status, why = "survived", ""
        finally:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(original)
        results.append((r, status, why))
        write_result(results, args, quiet=True)  # a run cut short keeps what it has
        print(f"[{k + 1}/{len(rows)}] {r['id']} {r['file']}:{r['line']} {r['rule']}: {status} "
              f"({time.time() - t0:.0f} s) {why}", flush=True)
    sh("cmake --build --preset release", src, args.timeout)  # leave the scratch build unmutated
    write_result(results, args)


def write_result(results, args, quiet=False):
    counts = {}
    for _, s, _ in results:
        counts[s] = counts.get(s, 0) + 1
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    with open(args.result, "w", encoding="utf-8") as fh:
        fh.write(f"# Last mutation run ({stamp})\n\n")
        fh.write(f"Command: `python3 tests/mutation/mutate.py run" + (f" --only '{args.only}'" if args.only else "") +
                 (f" --ids {args.ids}" if args.ids else "") + (" --skip-done" if args.skip_done else "") +
                 (f" --limit {args.limit}" if args.limit else "") + "`\n\n")
        fh.write("Counts: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + f" of {len(results)}.\n\n")
        fh.write("| id | file:line | rule | status | evidence |\n| --- | --- | --- | --- | --- |\n")
        for r, s, why in results:
            fh.write(f"| {r['id']} | {r['file']}:{r['line']} | {r['rule']} | {s} | {why.replace('|', '/')} |\n")
    if not quiet:
        print("wrote", args.result, counts)


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("generate")
    sub.add_parser("relocate")
    r = sub.add_parser("run")
    r.add_argument("--only", default="")
    r.add_argument("--limit", type=int, default=0)
    r.add_argument("--ids", default="", help="comma-separated mutation ids to run")
    r.add_argument("--skip-done", action="store_true", help="skip ids already in a LAST_RESULT*.md table")
    r.add_argument("--scratch", default="/tmp/mdnpg-mutants")
    r.add_argument("--timeout", type=int, default=1800)
    r.add_argument("--result", default=os.path.join(HERE, "LAST_RESULT.md"), help="where to write the result table")
    a = ap.parse_args()
    if a.cmd == "generate":
        generate()
    elif a.cmd == "relocate":
        relocate()
    else:
        run(a)


if __name__ == "__main__":
    main()
