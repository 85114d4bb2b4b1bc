"""test_delta_path.py -- `delta path X0 Y0 Z0 X1 Y1 Z1 ACC DT`: the CSV form (header, one
row per cycle and the last at the end time, 17 significant digits, no "-0"), the refusal
of a move outside the workspace (exit 2, one line naming the point), --params, and the
usage errors (exit 1). The path itself (end time, peak acceleration, the straight line,
the derivatives) is checked in C by tests/path; the workspace check of a whole path by
tests/path/test_path_workspace.c."""
import csv
import io
import math
import re

import pytest

from conftest import ACC1, ACC2, CYCLE, HOME, TARGET1, TARGET2

HEADER = ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]


def rows_of(r):
    assert r.returncode == 0, r.stderr
    table = list(csv.reader(io.StringIO(r.stdout)))
    assert table[0] == HEADER
    return [[float(x) for x in row] for row in table[1:]]


def test_csv_rows_one_per_cycle(delta):
    rows = rows_of(delta("path", *HOME, *TARGET1, ACC1, CYCLE))
    assert all(len(r) == 10 for r in rows)
    # t = k·dt, then one last row after at most one more cycle (the end time)
    for k, r in enumerate(rows[:-1]):
        assert r[0] == k * CYCLE
    assert rows[-2][0] < rows[-1][0] <= rows[-2][0] + CYCLE
    # it starts at rest at p0 and ends at rest at p1, as typed
    assert rows[0][1:4] == list(HOME) and rows[0][4:] == [0.0] * 6
    assert rows[-1][1:4] == list(TARGET1) and rows[-1][4:] == [0.0] * 6


def test_full_precision_no_negative_zero(delta):
    r = delta("path", *HOME, *TARGET1, ACC1, CYCLE)
    # %.17g: every field is the library's double exactly
    for line in r.stdout.splitlines()[1::50]:
        for text in line.split(","):
            assert "%.17g" % float(text) == text
    assert "-0," not in r.stdout and not r.stdout.startswith("-0")


def test_zero_length_move_is_one_row(delta):
    rows = rows_of(delta("path", *HOME, *HOME, ACC1, CYCLE))
    assert rows == [[0.0, *HOME, 0, 0, 0, 0, 0, 0]]


@pytest.mark.parametrize("p0,p1,which", [
    (HOME, (0.5, -0.7, 0.0), "end point"),          # outside the radius
    (HOME, (0.0, -0.95, 0.0), "end point"),         # below the workspace
    ((0.0, -0.55, 0.0), TARGET1, "start point"),    # above the workspace
    ((0.4, -0.7, 0.3), HOME, "start point"),        # outside the radius
])
def test_outside_workspace(delta, p0, p1, which):
    r = delta("path", *p0, *p1, ACC1, CYCLE)
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1
    p = p1 if which == "end point" else p0
    assert lines[0] == (f"delta: path: {which} ({p[0]:g}, {p[1]:g}, {p[2]:g}): outside the "
                        "workspace (radius 0.45 m, y in [-0.92, -0.6] m)")


def test_params_file_workspace(delta, tmp_path):
    # --params is honoured: a smaller workspace refuses a move the default one accepts
    f = tmp_path / "small.params"
    f.write_text("[workspace]\nWorkspaceRadius = 0.2\n")
    assert delta("path", *HOME, *TARGET2, ACC2, CYCLE).returncode == 0
    r = delta("path", *HOME, *TARGET2, ACC2, CYCLE, "--params", f)
    assert r.returncode == 2 and "end point" in r.stderr and "radius 0.2" in r.stderr
    r = delta("path", "--params", f, *HOME, -0.1, -0.75, 0.1, ACC1, CYCLE)
    assert r.returncode == 0, r.stderr


# The safe-stop rule of Main1 (tasks/README.md, "The safe stop stays inside"; the same move
# and verdicts as tests/main1/test_main1_stopmargin.c, whose own computation says where the
# bus master's common stop ramp ends): across the cylinder to 20 mm inside the wall, 160 m/s^2
# is refused at the drives' 4000 rad/s^2 and 60 m/s^2 accepted; the path alone passes.
WALL_START, WALL_TARGET = (-0.3, -0.75, 0.0), (0.43, -0.75, 0.0)


def test_stop_decel_refuses_what_main1_refuses(delta):
    assert delta("path", *WALL_START, *WALL_TARGET, 160, CYCLE).returncode == 0
    r = delta("path", *WALL_START, *WALL_TARGET, 160, CYCLE, "--stop-decel", 4000)
    assert r.returncode == 2 and r.stdout == ""
    line = r.stderr.strip()
    assert re.match(r"delta: path: point at t = [0-9.]+ s \(.*\): the safe stop from it ends "
                    r"[0-9.]+ mm outside the workspace \(radius 0.45 m", line), line
    r = delta("path", *WALL_START, *WALL_TARGET, 60, CYCLE, "--stop-decel", 4000)
    assert r.returncode == 0, r.stderr
    # a softer quick stop needs more room: 60 m/s^2 no longer fits at 2000 rad/s^2
    r = delta("path", *WALL_START, *WALL_TARGET, 60, CYCLE, "--stop-decel", 2000)
    assert r.returncode == 2 and "safe stop" in r.stderr


@pytest.mark.parametrize("args", [
    [],
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--stop-decel"],          # without its value
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--stop-decel", 0],       # not > 0
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--stop-decel", -4000],
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--stop-decel", "4000x"],
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--stop-decel", "inf"],
    [0, -0.7, 0, 0, -0.8, 0, 80],                      # too few
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, 1],             # too many
    [0, -0.7, 0, 0, -0.8, 0, 80, "x"],                 # not a number
    [0, -0.7, 0, "nan", -0.8, 0, 80, 4e-4],            # not finite
    [0, -0.7, 0, 0, -0.8, 0, "inf", 4e-4],
    [0, -0.7, 0, 0, -0.8, 0, 0, 4e-4],                 # ACC <= 0
    [0, -0.7, 0, 0, -0.8, 0, -80, 4e-4],
    [0, -0.7, 0, 0, -0.8, 0, 80, 0],                   # DT <= 0
    [0, -0.7, 0, 0, -0.8, 0, 80, -4e-4],
    [0, -0.7, 0, 0, -0.8, 0, 80, 1e-300],              # more cycles than can be counted
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--bogus"],     # unknown option
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--friction"],  # not for a path
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--params"],    # option without its file
    [0, -0.7, 0, 0, -0.8, 0, 80, 4e-4, "--params", "/nonexistent/delta.params"],
])
def test_bad_arguments(delta, args):
    r = delta("path", *args)
    assert r.returncode == 1
    assert r.stdout == ""
    assert r.stderr.strip()


def test_usage_names_the_command(delta):
    r = delta("path", 0, -0.7, 0, 0, -0.8, 0, -1, 4e-4)
    assert "ACC" in r.stderr and "usage: delta path" in r.stderr


def test_demo_output(delta, vectors):
    r = delta("demo")
    assert r.returncode == 0, r.stderr
    out = r.stdout
    home = vectors["home"]["p"]
    assert f"p = (0.000000, {home[1]:.6f}, 0.000000) m" in out
    # one summary per reference move, its cycle count that of its end time at 0.4 ms
    moves = re.findall(r"end time ([0-9.]+) s = ([0-9]+) cycles of 0.4 ms", out)
    peaks = re.findall(r"peak \|a\| ([0-9.]+) m/s\^2", out)
    assert len(moves) == len(peaks) == 2
    for tf, cycles in moves:
        # tf printed to 6 decimals: the count may sit one either side of the rounding
        assert abs(int(cycles) - float(tf) / CYCLE) <= 1


def test_demo_arguments(delta):
    assert delta("demo", "extra").returncode == 1
    assert delta("demo", "--friction").returncode == 1
