"""test_boundaries.py -- the module boundary check (mk/check_boundaries.sh, run first by
`make test`): the tree follows the include matrix mk/boundaries.txt and the cyclic robot
library with the generated code needs no SUNDIALS, libinih, stdio or heap; a tree or an
archive that breaks a rule fails the check and is named; tasks/ compiles with an include
root that offers only the PLC's application headers, robot/ and generated/."""
import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
CHECK = REPO / "mk" / "check_boundaries.sh"
BUILD = REPO / os.environ.get("BUILD", "build")
CYCLIC_LIBS = [BUILD / "lib" / "librobot.a", BUILD / "lib" / "libgenerated.a"]


def check(*args):
    return subprocess.run([str(CHECK), *map(str, args)], capture_output=True, text=True,
                          timeout=120)


def make(*args):
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE")}
    return subprocess.run(["make", "-s", "--no-print-directory", "-C", str(REPO),
                           f"BUILD={os.environ.get('BUILD', 'build')}", *args],
                          capture_output=True, text=True, timeout=300, env=env)


def test_tree_follows_the_matrix():
    r = check("includes", REPO)
    assert r.returncode == 0, r.stdout + r.stderr


def write(root, rel, *includes):
    f = root / rel
    f.parent.mkdir(parents=True, exist_ok=True)
    f.write_text("/* probe */\n" + "".join(f"#include {i}\n" for i in includes))


def test_include_violations_fail_and_are_named(tmp_path):
    (tmp_path / "mk").mkdir()
    shutil.copy(REPO / "mk" / "boundaries.txt", tmp_path / "mk")
    # allowed: line 2 onwards of each probe is its first include
    write(tmp_path, "robot/ok.c", '"robot/kinematics.h"', '"generated/delta_model.h"',
          "<math.h>")
    write(tmp_path, "generated/ok.c", '"generated/delta_jacobian.h"', '"generated/delta_param.h"')
    write(tmp_path, "params/ok.c", '"params/param_file.h"', '"robot/kinematics.h"')
    write(tmp_path, "tasks/ok.c", '"plc_runtime/plc_api.h"', '"robot/path.h"',
          '"generated/delta_dynmodel1.h"', '"plc_runtime/plc_types.h"')
    write(tmp_path, "cli/ok.c", '"cli/cli_common.h"', '"params/param_file.h"', '"common/parse_error.h"')
    write(tmp_path, "common/ok.h", "<stddef.h>")
    write(tmp_path, "common/bad.h", '"robot/robot_param.h"')
    write(tmp_path, "tests/any/ok.c", '"plc_runtime/plc_runtime.h"', '"cli/cli_common.h"')
    # violations
    write(tmp_path, "robot/bad.c", '"robot/path.h"', '"plc_runtime/plc_api.h"',
          '"params/param_file.h"')
    write(tmp_path, "generated/bad.c", '"robot/kinematics.h"', '"robot/robot_param.h"')
    write(tmp_path, "plc_runtime/bad.c", '"plc_runtime/plc_api.h"', '"robot/path.h"')
    write(tmp_path, "tasks/bad.c", '"plc_runtime/plc_runtime.h"', "<params/param_file.h>")
    write(tmp_path, "cli/bad.c", '"plc_runtime/plc_api.h"')
    write(tmp_path, "robot/short.c", '"kinematics.h"')
    write(tmp_path, "newfolder/x.c", "<stdio.h>")
    write(tmp_path, "robot/new.c", '"newfolder/x.h"')  # a folder the matrix does not know
    r = check("includes", tmp_path)
    assert r.returncode == 1
    named = sorted(line.split(": ")[0] for line in r.stdout.splitlines())
    assert named == sorted([
        "cli/bad.c:2", "common/bad.h:2", "generated/bad.c:2", "generated/bad.c:3", "newfolder/x.c", "plc_runtime/bad.c:3",
        "robot/bad.c:3", "robot/bad.c:4", "robot/new.c:2", "robot/short.c:2", "tasks/bad.c:2",
        "tasks/bad.c:3"]), r.stdout
    assert 'includes "plc_runtime/plc_api.h", but robot/ may include only: robot/ generated/' \
        in r.stdout


def test_cyclic_library_needs_no_io_heap_or_solver():
    r = check("symbols", *CYCLIC_LIBS)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "none from SUNDIALS, libinih, stdio, the heap or blocking calls" in r.stdout


def test_symbol_violations_fail_and_are_named(tmp_path):
    src = tmp_path / "bad.c"
    src.write_text(
        "#include <stdio.h>\n#include <stdlib.h>\n"
        "int ini_parse(const char *, void *, void *);\n"
        "void *IDACreate(void *);\n"
        "struct RobotParameter;\n"
        "int kin_forward(const struct RobotParameter *, const double *, double *, void *);\n"
        "int bad(void) {\n"
        "    void *m = malloc(8);\n"
        "    printf(\"%p\", m);\n"
        "    free(m);\n"
        "    return ini_parse(0, 0, 0) + (IDACreate(0) != 0) + kin_forward(0, 0, 0, 0);\n"
        "}\n")
    obj, lib = tmp_path / "bad.o", tmp_path / "libbad.a"
    subprocess.run(["cc", "-std=c99", "-O0", "-c", str(src), "-o", str(obj)], check=True)
    subprocess.run(["ar", "rcs", str(lib), str(obj)], check=True)
    r = check("symbols", lib, *CYCLIC_LIBS)
    assert r.returncode == 1
    out = r.stdout
    for what, sym in (("SUNDIALS", "IDACreate"), ("libinih", "ini_parse"),
                      ("stdio or file I/O", "printf"), ("the heap", "malloc"), ("the heap", "free")):
        line = next((l for l in out.splitlines() if f"need {what}:" in l), "")
        assert sym in line.split(), out
    # kin_forward is defined by librobot.a, one of the archives checked together
    assert "kin_forward" not in out


def test_tasks_compile_with_only_their_include_root(tmp_path):
    r = make("tasks-include-root", "print-tasks-cppflags")
    assert r.returncode == 0, r.stderr
    flags = r.stdout.split()
    assert "-I." not in flags and not any(f.startswith("-I") and f != f"-I{BUILD.name}/include/tasks"
                                           and not f.endswith("/include/tasks") for f in flags)

    def compiles(include):
        src = tmp_path / "probe.c"
        src.write_text(f"#include {include}\nint probe;\n")
        return subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Werror",
                               "-fsyntax-only", *flags, str(src)], cwd=REPO,
                              capture_output=True, text=True).returncode == 0

    for ok in ('"plc_runtime/plc_api.h"', '"robot/kinematics.h"', '"robot/path_workspace.h"',
               '"robot/dynmodel.h"', '"generated/delta_model.h"', "<math.h>"):
        assert compiles(ok), ok
    for bad in ('"plc_runtime/plc_runtime.h"', '"plc_runtime/plc_image.h"',
                '"params/param_file.h"', '"cli/cli_common.h"', '"tests/support/reference.h"',
                '"tests/support/ida_reference.h"'):
        assert not compiles(bad), bad


def test_tasks_rule_builds_with_the_staged_root(tmp_path):
    # The make rule itself, on a copy of the tree with two temporary programs in tasks/:
    # one that includes what a program may (it compiles into build/obj/tasks/) and one
    # that reaches for the runtime's internals (it does not).
    tree = tmp_path / "tree"
    shutil.copytree(REPO, tree, symlinks=True,
                    ignore=shutil.ignore_patterns("build", "build-*", ".venv", ".git",
                                                  "__pycache__"))
    (tree / "tasks").mkdir(exist_ok=True)
    (tree / "tasks" / "probe_ok.c").write_text(
        '#include "plc_runtime/plc_api.h"\n#include "robot/path_workspace.h"\n'
        '#include "generated/delta_model.h"\nint probe_ok(void) { return 0; }\n')
    (tree / "tasks" / "probe_bad.c").write_text(
        '#include "plc_runtime/plc_runtime.h"\nint probe_bad(void) { return 0; }\n')
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE")}

    def build(obj):
        return subprocess.run(["make", "-s", "--no-print-directory", "-C", str(tree),
                               "BUILD=build", "SETUP_DEB=", obj],
                              capture_output=True, text=True, timeout=300, env=env)

    r = build("build/obj/tasks/probe_ok.o")
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tree / "build" / "obj" / "tasks" / "probe_ok.o").exists()
    r = build("build/obj/tasks/probe_bad.o")
    assert r.returncode != 0
    assert "plc_runtime/plc_runtime.h" in r.stderr
