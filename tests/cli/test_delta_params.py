"""test_delta_params.py -- `delta params write/check` and `--params FILE`: the written file
checks ok and is the shipped default file, an edited file reaches the command that reads
it, and bad files give the documented exit statuses with the field named. The defaults
being MODEL.md's is checked in C (tests/params/test_param_defaults.c), and so is what an
edited set does to the kinematics (tests/kinematics, test_edited_set_closes_the_loop)."""
import json
import re

import pytest

from conftest import REPO


@pytest.fixture
def default_file(delta, tmp_path):
    path = tmp_path / "robot.params"
    r = delta("params", "write", path)
    assert r.returncode == 0, r.stderr
    return path


def edit(path, name, value):
    """Replaces the value of key NAME in the parameter file at PATH."""
    text, n = re.subn(rf"(?m)^{name} = .*$", f"{name} = {value}", path.read_text())
    assert n == 1, name
    path.write_text(text)


def read_values(path):
    values = {}
    for line in path.read_text().splitlines():
        if "=" in line and not line.startswith(";"):
            key, value = line.split("=")
            values[key.strip()] = float(value)
    return values


def test_write_then_check(delta, default_file):
    r = delta("params", "check", default_file)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "ok\n"
    # `write` is what produced the shipped defaults, byte for byte.
    assert default_file.read_text() == (REPO / "robot" / "default.params").read_text()


def test_edited_file_changes_ik(delta, default_file):
    p = (0.1, -0.75, 0.05)
    edit(default_file, "lmitt", "0.055")
    assert read_values(default_file)["lmitt"] == 0.055
    base = delta("ik", *p)
    moved = delta("ik", *p, "--params", default_file)
    assert base.returncode == 0 and moved.returncode == 0, moved.stderr
    assert json.loads(moved.stdout)["theta"] != json.loads(base.stdout)["theta"]


def test_write_with_params_keeps_edits(delta, default_file, tmp_path):
    edit(default_file, "MassLoad", "0.3")
    out = tmp_path / "copy.params"
    r = delta("params", "write", out, "--params", default_file)
    assert r.returncode == 0, r.stderr
    assert read_values(out)["MassLoad"] == 0.3


@pytest.mark.parametrize("name, value, field", [
    ("l3", "abc", "geometry.l3"),         # not a number
    ("MassLoad", "-1", "masses.MassLoad"),  # rejected by the validator
    ("ThetaMax", "1.0", "limits.ThetaMax"),  # workspace outside the arm limits
])
def test_bad_file_is_usage_error(delta, default_file, name, value, field):
    edit(default_file, name, value)
    r = delta("ik", 0, -0.75, 0, "--params", default_file)
    assert r.returncode == 1
    assert r.stdout == ""
    assert field in r.stderr and "line " in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_check_invalid_file(delta, default_file):
    edit(default_file, "Middle12", "0.45")  # shaft shorter than the farthest point needs
    r = delta("params", "check", default_file)
    assert r.returncode == 2
    assert "geometry.Middle12" in r.stderr
    assert r.stdout == ""


def test_check_unknown_section(delta, tmp_path):
    path = tmp_path / "x.params"
    path.write_text("[geometry]\nl3 = 0.8\n[gemoetry]\n")
    r = delta("params", "check", path)
    assert r.returncode == 2
    assert "line 3" in r.stderr and "unknown section" in r.stderr


@pytest.mark.parametrize("args", [
    ("params",),
    ("params", "check"),
    ("params", "frobnicate", "x"),
    ("params", "check", "/nonexistent/robot.params"),
    ("params", "check", "/tmp"),  # a folder opens but cannot be read
    ("params", "check", "a", "b"),
    ("params", "check", REPO / "robot" / "default.params", "--friction"),  # id only
])
def test_usage_errors(delta, args):
    r = delta(*args)
    assert r.returncode == 1
    assert r.stderr.startswith("delta: ") or r.stderr.startswith("usage: delta params")


def test_write_to_missing_folder(delta, tmp_path):
    r = delta("params", "write", tmp_path / "no" / "x.params")
    assert r.returncode == 2
    assert "cannot create" in r.stderr
    assert list(tmp_path.iterdir()) == []
