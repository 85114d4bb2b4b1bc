"""test_codegen_stale.py -- make notices a stale generated/: in a copy of the tree, an edit
of a codegen input without `make codegen` makes `make` fail with the reason and the file;
`make codegen` then brings generated/ up to date and `make` builds again
(generated/generated.mk compares `sha256sum` of the inputs with generated/delta_sources.sha256)."""
import os
import pathlib
import shutil
import subprocess

REPO = pathlib.Path(__file__).resolve().parents[2]
STALE = ("generated/ is stale: codegen inputs changed since the last `make codegen`; "
         "run make codegen")
# Machine set-up (Debian packages, the venv) is done in the real tree; the copy must not
# redo it (it would touch the shared venv), so its stamps are switched off.
NO_SETUP = ["SETUP_DEB=", "SETUP_VENV="]


def _copy_tree(dst):
    ignore = shutil.ignore_patterns("build", ".git", "__pycache__", ".pytest_cache")
    shutil.copytree(REPO, dst, symlinks=True, ignore=ignore)  # .venv stays a link


def _make(tree, *args):
    return subprocess.run(["make", "-j4", "--no-print-directory"] + NO_SETUP + list(args),
                          cwd=tree, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, MAKEFLAGS="", BUILD="build"))  # the copy's own build/, also under make test-sanitize


def test_make_refuses_stale_generated_until_make_codegen(tmp_path):
    tree = tmp_path / "tree"
    _copy_tree(tree)
    assert _make(tree, "generated-fresh").returncode == 0  # the committed state is fresh
    edited = tree / "codegen" / "delta_codegen" / "status.py"
    with open(edited, "a", encoding="utf-8") as f:
        f.write("# an edit without make codegen\n")
    r = _make(tree)
    assert r.returncode != 0
    assert STALE in r.stderr
    assert "changed: codegen/delta_codegen/status.py" in r.stderr
    assert not (tree / "build" / "lib" / "libgenerated.a").exists()  # nothing generated built
    r = _make(tree, "codegen")
    assert r.returncode == 0, r.stderr
    r = _make(tree)
    assert r.returncode == 0, r.stderr
    assert STALE not in r.stderr
    assert (tree / "build" / "lib" / "libgenerated.a").exists()


def test_schema_edit_is_noticed_too(tmp_path):
    tree = tmp_path / "tree"
    _copy_tree(tree)
    schema = tree / "codegen" / "robot_param.schema"
    schema.write_text(schema.read_text().replace("0.800,forearm length", "0.810,forearm length"))
    r = _make(tree, "generated-fresh")
    assert r.returncode != 0
    assert STALE in r.stderr and "changed: codegen/robot_param.schema" in r.stderr
