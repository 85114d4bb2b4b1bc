"""test_delta_hardening.py -- the defects issue 10 found in `delta`, each refused cleanly
before any computation: a coordinate of 1e100 is outside the workspace (exit 2, not
"too many cycles"), a cycle time of 1e-9 s is refused at once (exit 1) instead of computing
for hours, a closed output pipe ends with the documented exit 2 and a message (not status
141), and a parameter outside its plausible range (GearRatio = 1e308) is refused by name.
The delta tool comes from DELTA_BIN (see conftest.py)."""
import os
import subprocess
import time

import pytest

HOME = (0.0, -0.6545, 0.0)
TARGET = (-0.1, -0.75, 0.3)


@pytest.mark.parametrize("p0,p1,which", [
    ((1e100, 0, 0), TARGET, "start point"),
    (HOME, (0, -1e100, 0), "end point"),
])
def test_far_coordinate_is_outside_the_workspace(delta, p0, p1, which):
    r = delta("path", *p0, *p1, 80, 4e-4)
    assert r.returncode == 2, r.stderr
    assert r.stdout == ""
    assert f"delta: path: {which}" in r.stderr and "outside the workspace" in r.stderr


def test_tiny_cycle_time_refused_at_once(delta):
    # tf = 0.154 s at 1e-9 s would be 1.5e8 rows, each checked and printed.
    t0 = time.monotonic()
    r = delta("path", *HOME, *TARGET, 80, 1e-9)
    assert time.monotonic() - t0 < 5
    assert r.returncode == 1
    assert r.stdout == ""
    assert "more than 1000000" in r.stderr and "DT = 1e-09 s" in r.stderr


def test_closed_output_pipe(delta):
    exe = os.environ.get("DELTA_BIN")
    rd, wr = os.pipe()
    os.close(rd)  # the reader is gone before the first row: every write fails
    try:
        r = subprocess.run([exe, "path", *map(str, HOME), *map(str, TARGET), "80", "4e-4"],
                           stdout=wr, stderr=subprocess.PIPE, text=True, timeout=60)
    finally:
        os.close(wr)
    assert r.returncode == 2, r.returncode  # not -13 (killed by SIGPIPE, shell status 141)
    assert "delta: path: writing the output failed: Broken pipe" in r.stderr


@pytest.mark.parametrize("line,field", [
    ("[drives]\nGearRatio = 1e308\n", "drives.GearRatio"),
    ("[masses]\nMassLoad = 1e308\n", "masses.MassLoad"),
])
def test_implausible_parameter_refused(delta, tmp_path, line, field):
    f = tmp_path / "p.params"
    f.write_text(line)
    r = delta("demo", "--params", f)
    assert r.returncode == 1
    assert "inf" not in r.stdout
    assert field in r.stderr and "plausible range" in r.stderr


@pytest.mark.parametrize("args", [
    ("fk", 0.1, 0.2, 0.3),
    ("ik", 0, -0.6545, 0),
    ("jac", 0, -0.6545, 0, 0.1, 0.2, 0.3, 1, 2, 3),
    ("id", 0.1, 0.2, 0.3, 0, 1, 1, 1, 0, 2, 2, 2, 0),
    ("demo",),
])
def test_full_output_is_an_error(args):
    """A standard output that cannot be written (/dev/full: ENOSPC at the flush) is a message
    and exit 2, as for `delta path`; every command used to exit 0 having written nothing."""
    exe = os.environ.get("DELTA_BIN", "build/bin/delta")
    with open("/dev/full", "w") as full:
        r = subprocess.run([exe, *map(str, args)], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=60)
    assert r.returncode == 2, r.stderr
    assert f"delta: {args[0]}: writing the output failed: No space left on device" in r.stderr


@pytest.mark.parametrize("i", range(12))
def test_id_inputs_bounded(delta, i):
    """Every input of `delta id` beyond any motion of the robot is refused naming it, as
    `delta jac` refuses input its kinematics cannot answer (accelerations of 1e300 rad/s^2
    used to give torques of 8.5e297 N m, exit 0)."""
    args = [0.1, 0.2, 0.3, 0, 1, 1, 1, 0, 2, 2, 2, 0]
    args[i] = 1e300
    r = delta("id", *args)
    assert r.returncode == 2, r.stdout
    assert r.stdout == ""
    name = ("T", "W", "A")[i // 4] + str(i % 4 + 1)
    assert f"{name} = 1e+300" in r.stderr and "outside the plausible range" in r.stderr


def test_params_write_empty_name(delta):
    """`delta params write ""` says that no file name was given (it said "cannot replace : ...")."""
    r = delta("params", "write", "")
    assert r.returncode != 0
    assert "no file name given" in r.stderr
    assert "cannot replace :" not in r.stderr
