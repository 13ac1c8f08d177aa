"""Hostile inputs to every reader: documents nested a few hundred thousand levels deep (which
used to crash the readers with a stack overflow in the recursive printing of the value) and
nesting just past the limit give exit 2 with the file and the reason, nothing on stdout; nesting
at the limit is parsed (and then rejected or accepted on its merits, never by the depth rule)."""
import os
import struct
import tempfile

from cli_harness import check, finish, run

LIMIT = 64  # kMaxJsonDepth (tabular/include/mdnpg/tabular/json_input.hpp)


def nested(depth, inner=""):
    return "[" * depth + inner + "]" * depth


with tempfile.TemporaryDirectory() as tmp:
    def write(name, text, binary=False):
        p = os.path.join(tmp, name)
        with open(p, "wb" if binary else "w") as fh:
            fh.write(text)
        return p

    cases = {
        "model": lambda p: ("exact", "--mdp", p),
        "theta": lambda p: ("exact", "--theta", p),
        "W": lambda p: ("graph", "--matrix", p),
    }
    for depth in (LIMIT + 1, 300000):
        docs = {
            "model": '{"num_states": ' + nested(depth) + "}",
            "theta": '{"theta": ' + nested(depth) + "}",
            "W": '{"W": ' + nested(depth) + "}",
        }
        for what, text in docs.items():
            path = write(f"{what}-{depth}.json", text)
            rc, out, err = run(*cases[what](path))
            check(f"{what} nested {depth} deep: exit 2", rc == 2, f"rc={rc} err={err[:300]}")
            check(f"{what} nested {depth} deep: names the file and the limit",
                  path in err and "nesting depth" in err and str(LIMIT) in err, err[:300])
            check(f"{what} nested {depth} deep: nothing on stdout", out == "", out[:200])
    # A trace whose JSON header is deeply nested.
    header = ('{"config": ' + nested(300000) + "}").encode()
    path = write("deep.trace", b"MDNPGTR1" + struct.pack("<I", len(header)) + header, binary=True)
    rc, out, err = run("trace", path)
    check("trace header nested 300000 deep: exit 2 naming the file", rc == 2 and path in err and "nesting depth" in err,
          f"rc={rc} err={err[:300]}")
    # At the limit the depth rule does not fire: the reader judges the content.
    path = write("theta-at-limit.json", '{"theta": ' + nested(LIMIT - 1) + "}")
    rc, out, err = run("exact", "--theta", path)
    check("theta nested exactly to the limit: rejected for its content, not its depth",
          rc == 2 and "nesting depth" not in err, f"rc={rc} err={err[:300]}")
    # Resource limits: a model whose rows alone would need 1.1e11 bytes, from a 150-byte file, is
    # refused before anything is allocated (the process stays small); --max-memory lowers the limit
    # (the default GridWorld then refused), and a bad size is a usage error.
    import resource
    big = write("big.json", '{"num_states": 40000000, "num_actions": 50, "sparse_transitions": [[0,0,0,1,0]], '
                            '"initial_distribution": [1], "gamma": 0.9, "horizon": 5}')
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    rc, out, err = run("exact", "--mdp", big)
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    check("oversized model refused before allocation", rc == 2 and "memory = 112320000000 bytes" in err and out == "", err)
    check("oversized model: the process stayed under 200 MB", after < 200 * 1024, f"max RSS {after} KB (before {before})")
    rc, out, err = run("exact", "--max-memory", "1K")
    check("--max-memory 1K refuses the default model", rc == 2 and "limit of 1024 bytes" in err, err)
    rc, out, err = run("exact", "--max-memory=64M")
    check("--max-memory=64M runs the default model", rc == 0, err)
    rc, out, err = run("exact", "--max-memory", "12Q")
    check("a bad size is exit 2 naming max-memory", rc == 2 and "max-memory = 12Q" in err, err)

finish()
