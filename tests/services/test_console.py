"""test_console.py -- a running `plc run` of the shipped table (tasks/tasks.cfg) operated
from another process through its command console: the Start motors page's order, home, a
9.6 move to its target, refusals with their codes, two clients at once, a full queue, and
the same answers from a real-time PLC."""
import math
import os
import re
import subprocess

import pytest

from plc_process import PLC, REPO, Client, Plc, parse_answer, shipped_table_text

# thesis 9.6 / MODEL.md: home (0, -0.6545, 0) -> (-0.1, -0.75, 0.3) at 80 m/s^2
TARGET = (-0.1, -0.75, 0.3)
# the twin's drives hold a set pose within their position loop's steady error; the demo's
# moves end within 1e-4 m of their targets (tests/demo): 1 mm is far above that and far
# below any real miss (the move is 330 mm long)
AT_TARGET_M = 1e-3
# emulated seconds a motor start takes: brake 0.5 s at most + homing, per step
# (tasks/main/motors.h MOTORS_STEP_TIMEOUT_S = 1 s); wall = emulated / pace, plus slack
START_WALL_S = 10


def p_act(st):
    return tuple(float(v) for v in st["p_act"].split(","))


@pytest.fixture
def paced(tmp_path):
    plc = Plc(tmp_path / "console.sock", "--emulate", "x20cp1486", "--pace", "2")
    yield plc
    plc.close()


def start_motors_in_order(c):
    """8.3's Start motors page: axis 2 before axis 1 is refused; axis 1, then 2-4."""
    early = c.answer("axis on 2")
    assert not early["accepted"] and early["code"] == "AXIS_ORDER", early
    assert c.answer("axis on 1")["accepted"]
    c.wait_status(lambda s: int(s["axes_ready"]) & 1, START_WALL_S, "axis 1 powered and homed")
    for axis in (2, 3, 4):
        a = c.answer(f"axis on {axis}")
        assert a["accepted"], a
    st = c.wait_status(lambda s: s["motors_on"] == "1", START_WALL_S, "motors on")
    assert int(st["axes_ready"]) == 0b1111


def test_operated_through_the_console(paced):
    c = Client(paced.sock)
    start_motors_in_order(c)
    home = c.answer("home")
    assert home["accepted"], home
    assert parse_next(c)["kind"] == "workspace"
    c.wait_status(lambda s: s["at_home"] == "1", START_WALL_S, "at home")

    move = c.answer("move %g %g %g 80" % TARGET)
    assert move["accepted"] and move["request"] == home["request"] + 1, move
    checked = parse_next(c)
    assert checked["kind"] == "workspace" and checked["accepted"], checked
    st = c.wait_status(lambda s: s["state"] == "STATE_WAIT" and
                       math.dist(p_act(s), TARGET) < AT_TARGET_M, START_WALL_S, "at the target")
    assert st["error"] == "0"

    # outside the workspace: taken, then refused by STATE_CHECK_WORKSPACE, nothing moved
    out = c.answer("move 1 1 1 80")
    assert out["accepted"], out
    refused = parse_next(c)
    assert refused["kind"] == "workspace" and refused["code"] == "WORKSPACE", refused
    st = c.status()
    assert st["refused"] == "1" and st["code"] == "WORKSPACE"
    assert math.dist(p_act(st), TARGET) < AT_TARGET_M
    again = c.answer("move 0 -0.7 0 80")
    assert not again["accepted"] and again["code"] == "RESET_FIRST", again
    assert c.answer("reset")["accepted"]

    bad = c.answer("move 0 -0.7")
    assert not bad["accepted"] and bad["code"] == "BAD_ARGUMENT", bad
    assert "X Y Z ACC" in bad["text"]
    jog = c.answer("jog speed 0.1 1")   # motors on, no jog running
    assert not jog["accepted"] and jog["code"] == "NOT_JOGGING", jog
    c.close()


def parse_next(c):
    return parse_answer(c.line())


def test_two_clients_get_their_own_answers(paced):
    a, b = Client(paced.sock), Client(paced.sock)
    assert a.client != b.client
    # interleaved without waiting: STOP is taken in any state; a jog speed with the motors
    # off is refused (MOTORS_ON first)
    for n in range(1, 4):
        a.send(f"{n} stop")
        b.send(f"{100 + n} jog speed 0.1 1")
    for n in range(1, 4):
        x, y = parse_next(a), parse_next(b)
        assert (x["client"], x["request"], x["accepted"]) == (a.client, n, True), x
        assert (y["client"], y["request"], y["accepted"], y["code"]) == \
            (b.client, 100 + n, False, "MOTORS_OFF"), y
    a.close()
    b.close()


def test_full_queue_refused_with_its_code(paced):
    c = Client(paced.sock)
    n = 40    # more than the queue holds (COMMAND_QUEUE_MAX 16), sent in one write
    c.s.sendall(b"".join(b"%d stop\n" % (i + 1) for i in range(n)))
    answers = [parse_next(c) for _ in range(n)]
    assert sorted(x["request"] for x in answers) == list(range(1, n + 1))
    full = [x for x in answers if not x["accepted"]]
    assert full and all(x["code"] == "QUEUE_FULL" for x in full)
    # the queue answers the ones it took in arrival order
    taken = [x["request"] for x in answers if x["accepted"]]
    assert taken == sorted(taken) and len(taken) >= 16
    c.close()


def test_real_time_plc_answers_the_same(tmp_path):
    # real time on a shared VM: a host stall may stop a motion by its lag limit, so the
    # answers are asserted, not the motion; --reaction log keeps the classes cycling
    plc = Plc(tmp_path / "rt.sock", "--reaction", "log", "--duration", "20")
    try:
        c = Client(plc.sock)
        start_motors_in_order(c)
        home = c.answer("home")
        assert home["accepted"], home
        assert parse_next(c)["kind"] == "workspace"
        bad = c.answer("fly 1 2 3")
        assert not bad["accepted"] and bad["code"] == "BAD_ARGUMENT"
        c.close()
    finally:
        out = plc.close()
    assert "real-time mode" in out, out


def test_second_plc_on_the_same_socket_refused(paced):
    env = dict(os.environ, PLC_CONSOLE_SOCKET=paced.sock)
    r = subprocess.run([str(PLC), "run", "--emulate", "x20cp1486", "--duration", "1"],
                       cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1, r
    assert "service 'console' refused to start" in r.stdout + r.stderr
    assert "another process answers on it" in r.stdout + r.stderr
    # the first one still answers
    c = Client(paced.sock)
    assert c.answer("stop")["accepted"]
    c.close()


def test_force_from_the_console(tmp_path):
    # the shipped table has no [force]: refused; a copy with one allows Main1.status members
    shipped = Plc(tmp_path / "a.sock", "--emulate", "x20cp1486", "--pace", "2")
    try:
        c = Client(shipped.sock)
        c.send("force Main1.status.at_home 0")
        assert c.line().startswith("force refused:")
        assert c.status()["at_home"] == "1"
        c.close()
    finally:
        shipped.close()
    cfg = tmp_path / "force.cfg"
    cfg.write_text(shipped_table_text("\n[force]\nallow = Main1.status.*\n"))
    plc = Plc(tmp_path / "b.sock", "--config", str(cfg), "--emulate", "x20cp1486", "--pace", "2")
    try:
        c = Client(plc.sock)
        c.send("force Main1.status.at_home 0")
        assert c.line() == "forced Main1.status.at_home"
        assert c.status()["at_home"] == "0"   # what every consumer reads now
        c.send("forced")
        listed = c.line()
        assert listed.startswith("forced Main1.status.at_home := FALSE (BOOL) by console:"), listed
        assert c.line() == "end forced 1"
        c.send("force Main1.reply.code 3")   # not allowed by the pattern
        assert "not allowed to be forced" in c.line()
        c.send("release Main1.status.at_home")
        assert c.line() == "released Main1.status.at_home"
        c.wait_status(lambda s: s["at_home"] == "1", 5, "the producer's value back")
        c.close()
    finally:
        out = plc.close()
    assert "FORCE Main1.status.at_home := FALSE (BOOL) by console:" in out
    assert "FORCE RELEASED Main1.status.at_home" in out


def test_plc_console_runs_a_script(paced):
    # `plc console` as a script's tool: each `wait` holds the lines after it back until the
    # client's commands are answered and its condition holds (runtime time, paced)
    script = ("axis on 1\nwait answered\nmotors on\nwait motors_on 10\nhome\nwait at_home 10\n"
              "move %g %g %g 80\nwait idle 10\nstatus\nwait nothing\n" % TARGET)
    env = dict(os.environ, PLC_CONSOLE_SOCKET=paced.sock)
    r = subprocess.run([str(PLC), "console"], input=script, cwd=REPO, env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("plc console: client ")
    answers = [parse_answer(x) for x in lines if x.startswith("answer ")]
    assert [a["request"] for a in answers] == [1, 2, 3, 4]
    assert all(a["accepted"] for a in answers), answers
    for cond in ("answered", "motors_on", "at_home", "idle"):
        assert any(x.startswith(f"wait {cond} ok after ") for x in lines), (cond, lines)
    status = [x for x in lines if x.startswith("status ")][-1]
    p = tuple(float(v) for v in status.split("p_act=")[1].split()[0].split(","))
    assert math.dist(p, TARGET) < AT_TARGET_M, status
    assert any(x.startswith("wait refused:") for x in lines)   # `wait nothing`
    assert lines[-1] == "bye"


def test_plc_console_without_a_plc(tmp_path):
    r = subprocess.run([str(PLC), "console", "--socket", str(tmp_path / "none.sock")],
                       input="status\n", capture_output=True, text=True, timeout=30)
    assert r.returncode == 1
    assert "none.sock" in r.stderr and "is `plc run` with [service console] running?" in r.stderr


def test_stdin_is_a_client_when_asked(tmp_path):
    table = shipped_table_text()
    assert "[service console]\n" in table
    cfg = tmp_path / "stdin.cfg"
    cfg.write_text(table.replace("[service console]\n", "[service console]\nstdin = yes\n"))
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "s.sock"))
    r = subprocess.run([str(PLC), "run", "--config", str(cfg), "--emulate", "x20cp1486",
                        "--pace", "4", "--duration", "2"], input="status\nmotors on\n",
                       cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "status state=STATE_WAIT motors_on=0" in r.stdout
    assert "answer client=1 request=1 accepted" in r.stdout
    bad = cfg.read_text().replace("stdin = yes", "stdin = maybe")
    cfg.write_text(bad)
    r = subprocess.run([str(PLC), "run", "--config", str(cfg), "--emulate", "x20cp1486",
                        "--duration", "1"], cwd=REPO, env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 1 and "stdin = 'maybe': yes or no" in r.stderr, r.stderr


def test_service_option_errors_name_their_origin(tmp_path):
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "s.sock"))
    r = subprocess.run([str(PLC), "run", "--emulate", "x20cp1486", "--duration", "0.1",
                        "--service", "nope:a=1"], cwd=REPO, env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 1
    assert "tasks.cfg (--service nope): unknown service 'nope'" in r.stderr, r.stderr
    r = subprocess.run([str(PLC), "run", "--emulate", "x20cp1486", "--duration", "0.1",
                        "--service", "console:bogus=1"], cwd=REPO, env=env,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    # the table's own [service console] section, its keys set from the command line
    assert re.search(r"tasks\.cfg:\d+: service 'console' refused to declare: unknown option "
                     r"'bogus=1'", r.stderr), r.stderr
