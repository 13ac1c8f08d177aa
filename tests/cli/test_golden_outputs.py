"""The main job's outputs are pinned byte for byte: `mdnpg verify --quick` (the small variant of
the main job: check suite, both rate studies, experiments, report) writes exactly the files of
tests/data/golden/verify-quick.sha256, with those SHA-256 digests. A refactor that changes no
behaviour keeps every digest; a change of behaviour shows here as the list of files it changed,
and the manifest is regenerated on purpose with

    python3 tests/cli/test_golden_outputs.py build/bin/mdnpg --update

(then the commit says why the outputs changed). The full main job's outputs were compared the
same way before and after the architecture refactor (README, "Reproducibility").
"""
import hashlib
import os
import subprocess
import sys
import tempfile

from cli_harness import check, files_under, finish, run

MANIFEST = os.path.join(os.path.dirname(__file__), "..", "data", "golden", "verify-quick.sha256")


def digests(root):
    """{relative path: sha256} of every file below root."""
    return {k: hashlib.sha256(v).hexdigest() for k, v in files_under(root).items()}


def read_manifest(path):
    pinned = {}
    with open(path) as fh:
        for line in fh:
            if line.strip() and not line.startswith("#"):
                digest, name = line.rstrip("\n").split("  ", 1)
                pinned[name] = digest
    return pinned


def compare(pinned, got):
    """(missing, extra, changed) file lists."""
    missing = sorted(set(pinned) - set(got))
    extra = sorted(set(got) - set(pinned))
    changed = sorted(k for k in set(pinned) & set(got) if pinned[k] != got[k])
    return missing, extra, changed


with tempfile.TemporaryDirectory() as tmp:
    out_dir = os.path.join(tmp, "results")
    rc, out, err = run("verify", "--quick", "--out", out_dir, "--threads", "2", timeout=1800)
    check("mdnpg verify --quick exits 0", rc == 0, err[-2000:])
    got = digests(out_dir)
    if "--update" in sys.argv:
        with open(MANIFEST, "w") as fh:
            fh.write("# sha256  file (mdnpg verify --quick --out DIR, relative to DIR)\n")
            for k in sorted(got):
                fh.write(f"{got[k]}  {k}\n")
        print(f"wrote {MANIFEST} ({len(got)} files)")
    pinned = read_manifest(MANIFEST)
    missing, extra, changed = compare(pinned, got)
    check("the main job writes every pinned file", not missing, f"missing: {missing[:20]}")
    check("the main job writes no unpinned file", not extra, f"extra: {extra[:20]}")
    check("every output is byte-identical to its pinned digest", not changed, f"changed: {changed[:40]}")
    check("the manifest pins a non-trivial set of outputs", len(pinned) >= 20, f"{len(pinned)} files")
    # Negative controls: the comparison sees a one-byte change, a removed file and an added one.
    victim = os.path.join(out_dir, "check.json")
    if os.path.exists(victim):
        with open(victim, "rb") as fh:
            data = bytearray(fh.read())
        data[len(data) // 2] ^= 1
        with open(victim, "wb") as fh:
            fh.write(data)
        check("negative control: a flipped bit in check.json is seen", compare(pinned, digests(out_dir))[2] == ["check.json"])
        os.remove(victim)
        check("negative control: a missing file is seen", compare(pinned, digests(out_dir))[0] == ["check.json"])
        with open(os.path.join(out_dir, "unexpected.txt"), "w") as fh:
            fh.write("x")
        check("negative control: an extra file is seen", "unexpected.txt" in compare(pinned, digests(out_dir))[1])
finish()
