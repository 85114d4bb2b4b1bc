"""generate.py -- writes every generated C file of the Delta robot model into an output
folder (default generated/): `python codegen/generate.py [--out DIR]`, or `make codegen`.
Deterministic: it re-runs itself under PYTHONHASHSEED=0 so SymPy's ordering is fixed."""
import argparse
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


if __name__ == "__main__":
    main()
