"""The installed CMake package: `cmake --install BUILD --prefix P` installs the libraries,
headers, the program and the package config with its version file; an outside project
(tests/package/consumer) finds it with find_package(mdnpg CONFIG REQUIRED), links mdnpg::core
and runs. Its numbers equal the program's (V_H of the paper's GridWorld at the uniform policy,
`mdnpg exact --env gridworld --json`) and the closed form of the paper's ring
(rho = (1 + 2 cos(2 pi / 5)) / 3). Negative control: asking for a version the package does not
provide (99.0) must make the consumer's configure fail.

Usage: test_package.py BUILD_DIR CMAKE CXX_COMPILER BUILD_TYPE"""
import json
import math
import os
import subprocess
import sys
import tempfile

build, cmake, cxx, build_type = sys.argv[1:5]
counts = {"passed": 0, "failed": 0}


def check(name, cond, detail=""):
    counts["passed" if cond else "failed"] += 1
    if not cond:
        print(f"FAIL {name}: {detail}")


def sh(*args, cwd=None):
    return subprocess.run(list(args), capture_output=True, text=True, cwd=cwd, timeout=900)


consumer_src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "consumer")
with tempfile.TemporaryDirectory() as tmp:
    prefix = os.path.join(tmp, "prefix")
    p = sh(cmake, "--install", build, "--prefix", prefix)
    check("cmake --install exits 0", p.returncode == 0, p.stderr[-2000:])
    for rel in ("lib/cmake/mdnpg/mdnpgConfig.cmake", "lib/cmake/mdnpg/mdnpgConfigVersion.cmake",
                "lib/cmake/mdnpg/mdnpgTargets.cmake", "include/mdnpg/tabular/exact.hpp",
                "include/mdnpg/core/mdnpg.hpp", "lib/libmdnpg_tabular.a", "lib/libmdnpg_core.a", "bin/mdnpg"):
        check(f"installed {rel}", os.path.exists(os.path.join(prefix, rel)))

    def configure(out, *extra):
        return sh(cmake, "-S", consumer_src, "-B", out, f"-DCMAKE_PREFIX_PATH={prefix}", f"-DCMAKE_CXX_COMPILER={cxx}",
                  f"-DCMAKE_BUILD_TYPE={build_type}", *extra)

    out = os.path.join(tmp, "consumer-build")
    p = configure(out)
    check("the consumer finds the package", p.returncode == 0, p.stdout[-1500:] + p.stderr[-1500:])
    p = sh(cmake, "--build", out, "-j2")
    check("the consumer builds against mdnpg::core", p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:])
    exe = os.path.join(out, "consumer")
    if os.path.exists(exe):
        p = sh(exe)
        check("the consumer runs", p.returncode == 0, p.stderr[-1000:])
        got = dict(line.split() for line in p.stdout.splitlines() if line.strip())
        e = sh(os.path.join(prefix, "bin", "mdnpg"), "exact", "--env", "gridworld", "--json")
        value = json.loads(e.stdout)["value"] if e.returncode == 0 else float("nan")
        check("the consumer's V_H equals the installed program's", float(got.get("value", "nan")) == value,
              f"{got.get('value')} vs {value}")
        rho = (1 + 2 * math.cos(2 * math.pi / 5)) / 3
        # The Jacobi SVD of a 5 x 5 matrix is backward stable: 64 u covers its error here.
        check("the consumer's rho equals the ring's closed form",
              abs(float(got.get("rho", "nan")) - rho) <= 64 * 2.0 ** -53, f"{got.get('rho')} vs {rho}")
    # The installed generators (mdnpg::testing; rapidcheck is installed by .ci/setup.sh --tests).
    prop = os.path.join(out, "consumer_property")
    check("the consumer's property test with the installed generators builds", os.path.exists(prop))
    if os.path.exists(prop):
        p = sh(prop)
        check("the user's property holds and the false lemma is refuted",
              p.returncode == 0 and "property holds" in p.stdout and "false_lemma refuted" in p.stdout,
              p.stdout[-800:] + p.stderr[-500:])
    p = configure(os.path.join(tmp, "wrong-version"), "-DMDNPG_WANT_VERSION=99.0")
    check("negative control: a version the package lacks is refused", p.returncode != 0 and "99.0" in (p.stdout + p.stderr),
          p.stdout[-800:])
print(f"{counts['passed']} passed, {counts['failed']} failed")
sys.exit(1 if counts["failed"] else 0)
