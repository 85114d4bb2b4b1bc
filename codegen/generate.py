"""generate.py -- writes every generated C file of the Delta robot model into an output
folder (default generated/): `python codegen/generate.py [--out DIR]`, or `make codegen`.
Deterministic: it re-runs itself under PYTHONHASHSEED=0 so SymPy's ordering is fixed.
Last it writes delta_sources.sha256, the hashes of its inputs, which make compares with
`sha256sum` to refuse a stale generated/ (generated/generated.mk)."""
import argparse
import glob
import hashlib
import os
import sys
import time

if os.environ.get("PYTHONHASHSEED") != "0":
    env = dict(os.environ, PYTHONHASHSEED="0")
    os.execve(sys.executable, [sys.executable] + sys.orig_argv[1:], env)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from delta_codegen import files  # noqa: E402
from delta_codegen import dynmodel1, dynmodel2, initial, jacobian, param_files, status  # noqa: E402,E501

# The parameter schema's C, the status convention, the model's own files, then the dynamic
# models' (DynModel1/2, Jacobian, Initial).
ALL_FILES = (param_files.FILES + status.FILES + files.FILES + dynmodel1.FILES
             + dynmodel2.FILES + jacobian.FILES + initial.FILES)


REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SOURCES = "delta_sources.sha256"


def inputs():
    """The generator's inputs, repository-relative, in byte order: every codegen/*.py and
    codegen/*/*.py, the parameter schema and the pinned SymPy version. generated.mk lists
    the same patterns, sorted the same way (make's $(sort) is byte order too)."""
    pats = ["codegen/*.py", "codegen/*/*.py", "codegen/robot_param.schema",
            "codegen/requirements.txt"]
    found = set()
    for pat in pats:
        found.update(os.path.relpath(p, REPO).replace(os.sep, "/")
                     for p in glob.glob(os.path.join(REPO, pat)))
    return sorted(found, key=lambda s: s.encode())


def sources_text():
    """What `sha256sum FILE...` prints for the inputs, in that order."""
    lines = []
    for rel in inputs():
        with open(os.path.join(REPO, rel), "rb") as f:
            lines.append("%s  %s\n" % (hashlib.sha256(f.read()).hexdigest(), rel))
    return "".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "generated"))
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, make in ALL_FILES:
        t0 = time.time()
        text = make()
        with open(os.path.join(args.out, name), "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        if not args.quiet:
            print("codegen: %-28s %7d bytes  %5.1f s" % (name, len(text), time.time() - t0))
    with open(os.path.join(args.out, SOURCES), "w", encoding="utf-8", newline="\n") as f:
        f.write(sources_text())
    if not args.quiet:
        print("codegen: %-28s %d inputs" % (SOURCES, len(inputs())))


if __name__ == "__main__":
    main()
