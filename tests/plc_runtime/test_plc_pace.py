"""test_plc_pace.py -- `plc run --emulate x20cp1486 --pace`: the emulated timeline locked to
the wall clock. It keeps pace over 60 s at 1x, a 2 s SIGSTOP of the process delays the
timeline (said once, counted) but makes no cycle-time violation, and the statistics are the
emulated ones: the profile equals an unpaced run's byte for byte."""
import os
import pathlib
import re
import signal
import subprocess
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
PLC = REPO / os.environ.get("BUILD", "build") / "bin" / "plc"


def run(tmp_path, name, *args, stop_at=None, stop_s=0.0):
    """plc run ...; (wall seconds, exit status, output, profile JSON text)."""
    prof = tmp_path / f"{name}.json"
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / f"{name}.sock"))
    t0 = time.monotonic()
    p = subprocess.Popen([str(PLC), "run", "--emulate", "x20cp1486", "--profile", str(prof),
                          *args], cwd=REPO, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    if stop_at is not None:
        time.sleep(stop_at)
        p.send_signal(signal.SIGSTOP)
        time.sleep(stop_s)
        p.send_signal(signal.SIGCONT)
    out, _ = p.communicate(timeout=300)
    return time.monotonic() - t0, p.returncode, out, prof.read_text()


def slips(out):
    m = re.search(r"paced at ([\d.]+) x real time: (\d+) slips behind the wall clock, "
                  r"([\d.]+) s in all", out)
    assert m, out
    return int(m.group(2)), float(m.group(3))


def test_pace_keeps_the_wall_clock_over_60_s(tmp_path):
    load = "plc_runtime/examples/load.cfg"
    wall, rc, out, paced = run(tmp_path, "paced", "--pace", "--config", load, "--duration", "60")
    assert rc == 0, out
    # the bound: within 1 % of 60 s (the process start and exit are in it too)
    assert abs(wall - 60.0) <= 0.6, (wall, out)
    n, behind = slips(out)
    assert behind <= 0.6, out   # host hiccups over the 0.1 s slack re-anchored: within 1 %
    _, rc, out, free = run(tmp_path, "free", "--config", load, "--duration", "60")
    assert rc == 0, out
    assert paced == free   # the statistics are the emulated ones


def test_sigstop_delays_the_timeline_without_a_violation(tmp_path):
    # the shipped application on the twin, reaction = service: in real time a 2 s stall is
    # thousands of late cycles and service mode; paced, it only delays the timeline
    wall, rc, out, paced = run(tmp_path, "stopped", "--pace", "--duration", "5",
                               stop_at=1.5, stop_s=2.0)
    assert rc == 0, out                       # 2 would be cycle-time violations
    assert "cycle-time violations: 0" in out
    n, behind = slips(out)
    # the stop, re-anchored (once, or a few times more when the loaded host hiccups)
    assert n >= 1 and 1.9 <= behind <= 2.6, out
    assert out.count("paced emulation: the host fell") == 1
    assert 6.9 <= wall <= 8.0, wall               # 5 s of timeline + the 2 s stop
    _, rc, out, free = run(tmp_path, "free", "--duration", "5")
    assert rc == 0, out
    assert paced == free


def test_pace_refused_without_emulation_or_with_a_bad_factor():
    for args, what in ((["--pace"], "--pace needs --emulate"),
                       (["--emulate", "x20cp1486", "--pace", "0"], "not a positive factor"),
                       (["--emulate", "x20cp1486", "--pace", "abc"], "not a positive factor")):
        r = subprocess.run([str(PLC), "run", *args, "--duration", "1"], cwd=REPO,
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 1 and what in r.stderr, (args, r.stderr)
