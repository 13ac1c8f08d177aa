#!/usr/bin/env python3
"""`mdnpg exact` against the independent Python reference (tests/reference/exact_reference.py).

Usage: python3 tests/cli/test_exact_reference.py <path to mdnpg> <reference data dir> [-v]
(the reference data dir is unused here; -v prints the CLI's error messages).

1. For NUM_MODELS random models (fixed seeds, tests/reference/random_models.py), the reference
   itself is checked first: brute-force enumeration (route a) against the recursions, complex
   step and generating function (route b).
2. The binary is run as
       mdnpg exact --mdp model.json --theta theta.json --theta-other theta_other.json
                   --baseline b --json
   (and, for a few extra seeds, without the optional --theta-other/--baseline), the single JSON
   object on stdout is parsed, and every pinned key is compared elementwise with route (a).
3. Invalid inputs must exit 2, print nothing on stdout, and name the offending field on stderr.

Tolerance.  Elementwise mollified relative error |x - y| / max(|y|, 1) <= 1e-10, where y is the
reference.  Derivation: every quantity is a sum of at most (S*A)^H*S <= 5000 (enumeration) or
H*S^2*A <= 200 (DP) products of a few factors, each term of size <= a few (|r| <= 5, H <= 4, so
|R| <= 20 and ||sum psi||^2 <= 2H^2 = 32; the importance-weight moment is a sum of positive
terms).  Sums of positive terms, and products, have condition number ~1; recursive summation of
n terms has a relative error bound of about n * u (u = 2^-53 = 1.1e-16), i.e. <= 5000 * 1.1e-16
~ 6e-13 in the worst case and ~1e-14 typically, relative to max(|y|, 1) for the signed sums
(value, gradient, variance) whose terms are O(1).  The reference sums with math.fsum, so its
own error is ~1 ulp.  Hence a correct implementation is within ~1e-13 of the reference;
1e-10 is the issue's acceptance threshold, which leaves room for a different summation order
and for the large-logit cases (pi ~ e^-50) without hiding a wrong formula (a formula error is
O(1e-3) or larger on these models).
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # keep the source tree free of __pycache__
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "reference"))

import exact_reference as ref  # noqa: E402
import random_models  # noqa: E402

TOL = 1e-10                    # CLI vs reference (see the derivation above)
TOL_ROUTES = 1e-11             # reference route (a) vs route (b); observed <= 1e-14
SEEDS = range(40)              # full runs, with --theta-other and --baseline
SEEDS_DEFAULTS = range(40, 44)  # runs without the optional options (baseline defaults to 0)
TIMEOUT = 60.0

passed = 0
failed = 0
VERBOSE = "-v" in sys.argv[3:]


def ok():
    global passed
    passed += 1


def fail(msg):
    global failed
    failed += 1
    print("FAIL " + msg, flush=True)


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


def run(binary, args):
    """(returncode, stdout, stderr) or (None, '', reason) if it could not run."""
    try:
        p = subprocess.run([binary] + args, capture_output=True, text=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return None, "", "timed out after %g s" % TIMEOUT
    except OSError as e:
        return None, "", "could not run: %s" % e
    return p.returncode, p.stdout, p.stderr


class _NonFinite(ValueError):
    pass


def _reject_constant(name):
    raise _NonFinite("non-standard JSON constant %s" % name)


def parse_single_object(text):
    """The stdout must be exactly one JSON object (whitespace around it allowed)."""
    obj = json.loads(text, parse_constant=_reject_constant)
    if not isinstance(obj, dict):
        raise ValueError("stdout is JSON but not an object")
    return obj


# ----------------------------------------------------------------------------------------------
# 1 + 2: the reference against itself, then the binary against the reference
# ----------------------------------------------------------------------------------------------


def check_reference_routes(seed, case, ea):
    model = ref.load_model(case["model"])
    eb = ref.exact_by_recursion(model, case["theta"], case["theta_other"], case["baseline"])
    bad = ref.compare_results(eb, ea, TOL_ROUTES)
    for key, idx, x, y, e in bad:
        fail("reference-routes seed=%d key=%s index=%s recursion=%r enumeration=%r err=%.3g"
             % (seed, key, idx, x, y, e))
    if not bad:
        ok()


def check_binary_on_case(binary, tmp, seed, case, with_options):
    model = ref.load_model(case["model"])
    S, A, H = model.S, model.A, model.H
    theta_other = case["theta_other"] if with_options else None
    baseline = case["baseline"] if with_options else 0.0
    ea = ref.exact_by_enumeration(model, case["theta"], theta_other, baseline)
    if with_options:
        check_reference_routes(seed, case, ea)

    mp, tp, op = (os.path.join(tmp, "model_%d.json" % seed), os.path.join(tmp, "theta_%d.json" % seed),
                  os.path.join(tmp, "theta_other_%d.json" % seed))
    write_json(mp, case["model"])
    write_json(tp, {"theta": case["theta"]})
    args = ["exact", "--mdp", mp, "--theta", tp]
    if with_options:
        write_json(op, {"theta": case["theta_other"]})
        args += ["--theta-other", op, "--baseline", repr(float(baseline))]
    args.append("--json")
    rc, out, err = run(binary, args)
    if rc != 0:
        fail("seed=%d run exit=%r (expected 0) args=%s stderr=%r" % (seed, rc, " ".join(args), err.strip()[:500]))
        return
    try:
        got = parse_single_object(out)
    except ValueError as e:
        fail("seed=%d stdout is not a single JSON object (%s): %r" % (seed, e, out[:300]))
        return
    ok()

    # Shapes first (value scalar, gradient S x A, fisher d x d, state_distributions H x S).
    expected_shapes = {"value": (), "gradient": (S, A), "fisher": (S * A, S * A),
                       "state_distributions": (H, S), "reinforce_variance": ()}
    if with_options:
        expected_shapes["importance_weight_second_moment"] = ()
    shape_ok = True
    for key, shp in expected_shapes.items():
        if key not in got:
            fail("seed=%d key=%s missing from the output (keys: %s)" % (seed, key, sorted(got)))
            shape_ok = False
        elif ref.shape_of(got[key]) != shp:
            fail("seed=%d key=%s shape %s, expected %s" % (seed, key, ref.shape_of(got[key]), shp))
            shape_ok = False
    if shape_ok:
        ok()

    # Values, elementwise.
    keys = [k for k in expected_shapes if k in got and ref.shape_of(got[k]) == expected_shapes[k]]
    bad = ref.compare_results(got, ea, TOL, keys=keys)
    for key, idx, x, y, e in bad:
        fail("seed=%d key=%s index=%s mdnpg=%r reference=%r err=%.3g" % (seed, key, idx, x, y, e))
    if not bad:
        ok()


# ----------------------------------------------------------------------------------------------
# 3: invalid inputs
# ----------------------------------------------------------------------------------------------


def invalid_cases():
    """(name, model or raw text, theta, theta_other, words; one of which stderr must contain)."""
    base = random_models.random_case(1000)
    m0 = base["model"]
    S, A = m0["num_states"], m0["num_actions"]
    th = base["theta"]

    def model_with(**changes):
        m = json.loads(json.dumps(m0))
        for k, v in changes.items():
            m[k] = v(m) if callable(v) else v
        return m

    def set_row(m, row):
        t = m["transitions"]
        t[0][0] = row
        return t

    row = [1.0 / S] * S
    row[-1] = 1.0 - sum(row[:-1])
    c = []
    c.append(("row of P sums to 0.9", model_with(transitions=lambda m: set_row(m, [x * 0.9 for x in row])),
              th, None, ["transitions"]))
    neg = [0.0] * S
    neg[0], neg[1] = -0.25, 1.25
    c.append(("negative probability", model_with(transitions=lambda m: set_row(m, neg)), th, None, ["transitions"]))
    c.append(("probability is a string",
              model_with(transitions=lambda m: set_row(m, ["0.5"] + row[1:])), th, None, ["transitions"]))
    c.append(("model file is not JSON", "this is { not json", th, None, ["bad_model"]))
    c.append(("model file has a NaN literal",
              json.dumps(model_with(transitions=lambda m: set_row(m, [float("nan")] + row[1:]))), th, None,
              ["bad_model", "transitions"]))
    c.append(("transitions missing an action (S x (A-1) x S for state 0)",
              model_with(transitions=lambda m: [m["transitions"][0][:-1]] + m["transitions"][1:]),
              th, None, ["transitions"]))
    c.append(("transitions row of length S+1",
              model_with(transitions=lambda m: set_row(m, row + [0.0])), th, None, ["transitions"]))
    c.append(("gamma = 1.5", model_with(gamma=1.5), th, None, ["gamma"]))
    c.append(("horizon = 0", model_with(horizon=0), th, None, ["horizon"]))
    c.append(("initial_distribution sums to 0.5",
              model_with(initial_distribution=[0.5] + [0.0] * (S - 1)), th, None, ["initial_distribution"]))
    c.append(("theta has A+1 columns", m0, [r + [0.0] for r in th], None, ["theta"]))
    c.append(("theta has S-1 rows", m0, th[:-1], None, ["theta"]))
    c.append(("theta_other has A+1 columns", m0, th, [r + [0.0] for r in th], ["theta"]))
    c.append(("missing model file", None, th, None, ["does_not_exist"]))
    c.append(("missing theta file", m0, None, None, ["does_not_exist"]))
    return c


def check_invalid(binary, tmp):
    for name, model, theta, theta_other, words in invalid_cases():
        mp = os.path.join(tmp, "bad_model.json")
        tp = os.path.join(tmp, "bad_theta.json")
        op = os.path.join(tmp, "bad_theta_other.json")
        for p in (mp, tp, op):
            if os.path.exists(p):
                os.remove(p)
        if model is None:
            mp = os.path.join(tmp, "does_not_exist_model.json")
        elif isinstance(model, str):
            with open(mp, "w") as f:
                f.write(model)
        else:
            write_json(mp, model)
        if theta is None:
            tp = os.path.join(tmp, "does_not_exist_theta.json")
        else:
            write_json(tp, {"theta": theta})
        args = ["exact", "--mdp", mp, "--theta", tp]
        if theta_other is not None:
            write_json(op, {"theta": theta_other})
            args += ["--theta-other", op]
        args += ["--baseline", "0.5", "--json"]
        rc, out, err = run(binary, args)
        if VERBOSE:
            print("  [%s] exit=%r stderr: %s" % (name, rc, err.strip().replace("\n", " | ")))
        problems = []
        if rc != 2:
            problems.append("exit=%r (expected 2)" % rc)
        if out.strip():
            problems.append("stdout not empty: %r" % out[:200])
        if not any(w.lower() in err.lower() for w in words):
            problems.append("stderr does not mention %s: %r" % (" or ".join(words), err.strip()[:300]))
        if problems:
            fail("invalid-input [%s]: %s" % (name, "; ".join(problems)))
        else:
            ok()


def main():
    if len(sys.argv) < 2:
        print("usage: test_exact_reference.py <path to mdnpg> <reference data dir> [-v]")
        return 2
    binary = sys.argv[1]
    t0 = time.time()
    have_binary = os.path.isfile(binary) and os.access(binary, os.X_OK)
    if not have_binary:
        fail("binary not found or not executable: %s (only the reference self-consistency runs)" % binary)
    with tempfile.TemporaryDirectory(prefix="mdnpg_exact_ref_") as tmp:
        for seed in SEEDS:
            case = random_models.random_case(seed)
            if have_binary:
                check_binary_on_case(binary, tmp, seed, case, with_options=True)
            else:
                model = ref.load_model(case["model"])
                ea = ref.exact_by_enumeration(model, case["theta"], case["theta_other"], case["baseline"])
                check_reference_routes(seed, case, ea)
        if have_binary:
            for seed in SEEDS_DEFAULTS:
                check_binary_on_case(binary, tmp, seed, random_models.random_case(seed), with_options=False)
            check_invalid(binary, tmp)
    if VERBOSE:
        print("  (%.1f s)" % (time.time() - t0))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
