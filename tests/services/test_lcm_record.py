"""test_lcm_record.py -- the LCM recorder service ([service lcm], services/lcm/): a recorded
reference move decodes with the generated Python types in this (another) process, replays
with lcm-logplayer, holds every cycle in order; a stalled consumer gives one gap message of
the right count; the figure tool draws from the log's data."""
import json
import math
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = REPO / os.environ.get("BUILD", "build")
PLC = BUILD / "bin" / "plc"
TYPES = BUILD / "gen" / "lcm" / "python"
PLOTS = REPO / "services" / "lcm" / "lcm_plots.py"
sys.path.insert(0, str(TYPES))

import lcm  # noqa: E402
from plc_lcm import cycle_t, event_t, gap_t  # noqa: E402

T_CLASS1_NS = 400_000          # tasks/tasks.cfg: class #1 every 0.4 ms
TARGET_80 = (-0.1, -0.75, 0.3)  # MODEL.md 9.6: thesis-80's target [m]
CMD_MOVE = 1                    # MainCommandCode (tasks/main/main1_interface.h)


def read_log(path):
    out = {"PLC_CYCLE": [], "PLC_EVENT": [], "PLC_GAP": []}
    raw = []
    kind = {"PLC_CYCLE": cycle_t, "PLC_EVENT": event_t, "PLC_GAP": gap_t}
    for ev in lcm.EventLog(str(path), "r"):
        out[ev.channel].append(kind[ev.channel].decode(ev.data))
        raw.append((ev.channel, bytes(ev.data)))
    return out, raw


def run(*args, env=None):
    r = subprocess.run([str(PLC), *args], cwd=REPO, capture_output=True, text=True, env=env,
                       timeout=120)
    return r


@pytest.fixture(scope="module")
def move80(tmp_path_factory):
    d = tmp_path_factory.mktemp("lcm80")
    log = d / "thesis-80.lcmlog"
    r = run("demo", "thesis-80", "--record", str(log))
    assert r.returncode == 0, r.stderr
    return log, json.loads(r.stdout.splitlines()[0]), read_log(log)


def test_every_cycle_present_and_in_order(move80):
    _, demo, (msgs, _) = move80
    cyc = msgs["PLC_CYCLE"]
    assert not msgs["PLC_GAP"]
    # Emulated: polled at every bus instant, the recorder never falls behind, so cycles
    # 1..N are all there, each release on the 0.4 ms grid, each message's seq one more.
    assert [c.cycle for c in cyc] == list(range(1, len(cyc) + 1))
    assert [c.seq for c in cyc] == list(range(len(cyc)))
    assert all(c.t_ns == (c.cycle - 1) * T_CLASS1_NS for c in cyc)
    assert all(c.gap_before == 0 for c in cyc)
    # The move's window (demo's samples, in bus cycles) fits inside the log.
    assert len(cyc) > demo["samples"]
    # After the move the set TCP is its target (9.6), and the plate reached it within the
    # demo's 1e-4 m criterion of `reached`.
    last = cyc[-1]
    assert last.p_set == pytest.approx(TARGET_80, abs=1e-9)
    assert last.p_act == pytest.approx(TARGET_80, abs=1e-4)
    assert last.main_state == 0  # STATE_WAIT


def test_events_command_and_answer(move80):
    _, _, (msgs, _) = move80
    ev = msgs["PLC_EVENT"]
    assert [e.seq for e in ev] == list(range(len(ev)))
    moves = [e for e in ev if e.kind == "command" and e.code == CMD_MOVE]
    assert len(moves) == 1   # the demo sends one MOVE (its HOME is code 2)
    answers = [e for e in ev if e.kind == "answer" and e.cycle >= moves[0].cycle]
    assert answers and answers[0].accepted
    # Every command of the demo was answered (Main1's handshake: one answer per command).
    assert len([e for e in ev if e.kind == "command"]) == len([e for e in ev if e.kind == "answer"])


def test_replays_with_lcm_logplayer(move80, tmp_path):
    log, _, (_, raw) = move80
    out = tmp_path / "replay.lcmlog"
    r = subprocess.run(["lcm-logplayer", "-s", "1000", "-l", "file://%s?mode=w" % out, str(log)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    _, replayed = read_log(out)
    assert replayed == raw   # every message, in order, byte for byte


def test_stalled_consumer_gives_a_gap_of_the_right_count(tmp_path):
    log = tmp_path / "stall.lcmlog"
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "console.sock"))
    r = run("run", "--emulate", "x20cp1486", "--duration", "1", "--quiet", "--service",
            "lcm:file=%s,capacity=64,stall_at=0.2,stall_for=0.1" % log, env=env)
    assert r.returncode == 0, r.stderr
    msgs, _ = read_log(log)
    cyc, gaps = msgs["PLC_CYCLE"], msgs["PLC_GAP"]
    # The polls at t in [0.2, 0.3) s are skipped: 250 bus instants. Unread then are the
    # cycle released at 0.1996 s (it runs after that instant's poll) and the 250 of the
    # stall: 251 records, of which the ring keeps its 64; 187 are dropped in one run.
    assert len(gaps) == 1
    g = gaps[0]
    assert g.count == 0.1e9 / T_CLASS1_NS + 1 - 64
    first_kept = 0.1996e9 / T_CLASS1_NS + 1          # cycle 500
    assert g.first_cycle == first_kept + 64
    assert g.t_ns == 0.3e9                           # the cycle after the gap: at 0.3 s
    nums = [c.cycle for c in cyc]
    missing = sorted(set(range(1, 2501)) - set(nums))
    assert missing == list(range(g.first_cycle, g.first_cycle + g.count))
    after = next(c for c in cyc if c.cycle == g.first_cycle + g.count)
    assert after.gap_before == g.count
    assert nums == sorted(nums) and len(nums) + g.count == 1 / (T_CLASS1_NS * 1e-9)


@pytest.mark.parametrize("option, word", [("file=", "file"), ("capacity=1", "capacity"),
                                          ("capacity=x", "capacity"), ("stall_for=1", "stall_at"),
                                          ("url=nothing", "url"), ("colour=red", "unknown option")])
def test_bad_options_refused(tmp_path, option, word):
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "console.sock"))
    r = run("run", "--emulate", "x20cp1486", "--cycles", "10", "--quiet", "--service",
            "lcm:" + option, env=env)
    assert r.returncode == 1
    assert "service 'lcm'" in r.stderr and word in r.stderr
    assert not (REPO / "plc.lcmlog").exists()


def test_unwritable_file_refused(tmp_path):
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "console.sock"))
    r = run("run", "--emulate", "x20cp1486", "--cycles", "10", "--quiet", "--record",
            str(tmp_path / "no" / "such" / "dir.lcmlog"), env=env)
    assert r.returncode == 1 and "cannot write" in r.stderr


GEAR = 22.0   # MODEL.md GearRatio


def plate_y(theta):
    """MODEL.md: with the three upper arms at one angle theta the plate stays on the y axis,
    at y = -(l4 sin + l4r cos) - sqrt(l3^2 - (R_A + l4 cos - l4r sin - R_B)^2)."""
    l4, l4r, l3, ra, rb = 0.350, 0.030, 0.800, 0.200, 0.050
    return (-(l4 * math.sin(theta) + l4r * math.cos(theta))
            - math.sqrt(l3 ** 2 - (ra + l4 * math.cos(theta) - l4r * math.sin(theta) - rb) ** 2))


def synthetic_log(path, ff, lag_rad, n=500):
    """A log of n cycles written here: the figure tool must draw these numbers. At home
    (s_act = 0), the three drives' lag error rising to lag_rad (arm side) at the end."""
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for k in range(n):
        c = cycle_t()
        c.seq, c.cycle, c.t_ns = k, k + 1, k * T_CLASS1_NS
        c.main_state = 2 if 100 <= k < 400 else 0
        c.ff_source = ff
        c.gear_ratio = [GEAR, GEAR, GEAR, 10.0]
        c.lag_error = [GEAR * lag_rad * k / n] * 3 + [0.0]
        c.torque_drive = [0.5, -1.5, 2.5, 0.0]
        c.p_set = [0.01 * k, -0.75, 0.0]
        log.write_event(k * 400, "PLC_CYCLE", c.encode())
    log.close()


def png_summary(path):
    from PIL import Image
    with Image.open(path) as im:
        return json.loads(im.text["Description"])


def test_figures_draw_the_log_data(tmp_path):
    a, b = tmp_path / "a.lcmlog", tmp_path / "b.lcmlog"
    synthetic_log(a, 0, 0.002)
    synthetic_log(b, 2, 0.0005)
    err_a = abs(plate_y(0.002 * 499 / 500) - plate_y(0.0))
    err_b = abs(plate_y(0.0005 * 499 / 500) - plate_y(0.0))
    out = tmp_path / "fig"
    r = subprocess.run([sys.executable, str(PLOTS), "--types", str(TYPES), "--out", str(out),
                        str(a)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, str(PLOTS), "--types", str(TYPES), "--out", str(out),
                        "--compare", "ab", str(a), str(b)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("a-fig10_7-torque", "a-fig10_8-position", "a-fig10_9-speed",
                 "a-cycle-histogram", "ab-fig10_13-compare"):
        assert (out / (name + ".png")).stat().st_size > 10_000
    # The window: the motion (cycles 101..400) with 0.02 s (50 cycles) ahead, 0.1 s after.
    s = png_summary(out / "a-fig10_8-position.png")
    assert s["cycles"] == 500 and s["first_cycle"] == 51 and s["last_cycle"] == 500
    assert s["max_pos_error_m"] == pytest.approx(err_a, rel=1e-9)   # Newton to 1e-14 m
    assert s["final_p_set_m"] == pytest.approx([0.01 * 499, -0.75, 0.0])
    s = png_summary(out / "a-fig10_7-torque.png")
    assert s["max_abs_torque_drive_nm"] == [0.5, 1.5, 2.5, 0.0]
    s = png_summary(out / "a-cycle-histogram.png")
    assert s["periods"] == 499 and s["min_period_us"] == s["max_period_us"] == 400
    s = png_summary(out / "ab-fig10_13-compare.png")
    assert [run["ff_source"] for run in s["runs"]] == [0, 2]
    assert [run["max_pos_error_m"] for run in s["runs"]] == pytest.approx([err_a, err_b],
                                                                          rel=1e-9)


def test_main1_fk_agrees_with_the_tools(move80):
    """The tool's forward kinematics (services/lcm/delta_fk.py) against Main1's, both from
    the log: Main1.status.p_act is FK of the actual angles Main1 latched, one class-#1 cycle
    before the Axis_0i.state.s_act of the same record."""
    sys.path.insert(0, str(PLOTS.parent))
    import delta_fk
    _, _, (msgs, _) = move80
    cyc = [c for c in msgs["PLC_CYCLE"] if c.gear_ratio[0]]
    worst = 0.0
    for prev, c in list(zip(cyc, cyc[1:]))[::20]:
        p = delta_fk.fk([prev.s_act[i] / prev.gear_ratio[i] for i in range(3)], c.p_act)
        worst = max(worst, max(abs(p[k] - c.p_act[k]) for k in range(3)))
    assert worst < 1e-9   # both solve the same closure to far below a micrometre


def test_plc_demo_plot(tmp_path):
    out = tmp_path / "plots"
    r = run("demo", "thesis-80", "--plot", str(out))
    assert r.returncode == 0, r.stderr
    demo = json.loads(r.stdout.splitlines()[0])
    log = out / "thesis-80.lcmlog"
    msgs, _ = read_log(log)
    for name in ("fig10_7-torque", "fig10_8-position", "fig10_9-speed", "cycle-histogram"):
        png = out / ("thesis-80-%s.png" % name)
        assert png.stat().st_size > 10_000
        s = png_summary(png)
        assert s["log"] == str(log.resolve()) and s["cycles"] == len(msgs["PLC_CYCLE"])
    s = png_summary(out / "thesis-80-fig10_8-position.png")
    assert s["final_p_set_m"] == pytest.approx(TARGET_80, abs=1e-9)
    # The demo measures the same position error from the twin's true angles; the log has the
    # resolvers' quantised angles and the drives' lag error: the peaks agree within 20 %.
    assert s["max_pos_error_m"] == pytest.approx(demo["max_pos_error_m"], rel=0.2)


def test_provider_url_instead_of_the_file(tmp_path):
    """url = memq:// (LCM's in-process provider): every cycle published, no file written."""
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "console.sock"))
    r = subprocess.run([str(PLC), "run", "--emulate", "x20cp1486", "--cycles", "25", "--quiet",
                        "--service", "lcm:url=memq://"], cwd=tmp_path, capture_output=True,
                       text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "service 'lcm': 25 cycles" in r.stderr and "to memq://" in r.stderr
    assert not (tmp_path / "plc.lcmlog").exists()


def test_violation_is_an_event_and_flags_its_cycle(tmp_path):
    """--fault Main1:900:1000: class #1's cycle 1000 costs 0.9 ms more than its 0.4 ms
    allow, a cycle-time violation (reaction log: the run goes on). The log has it as an
    event and on the cycle message after it, and the count the runtime prints."""
    log = tmp_path / "viol.lcmlog"
    env = dict(os.environ, PLC_CONSOLE_SOCKET=str(tmp_path / "console.sock"))
    r = run("run", "--emulate", "x20cp1486", "--duration", "1", "--reaction", "log",
            "--fault", "Main1:900:1000", "--record", str(log), env=env)
    assert r.returncode == 2, r.stderr   # 2: the run had violations
    printed = int(r.stdout.split("cycle-time violations: ")[1].split()[0])
    assert printed >= 1
    msgs, _ = read_log(log)
    viol = [e for e in msgs["PLC_EVENT"] if e.kind == "violation"]
    assert sum(e.code for e in viol) == printed
    flagged = [c for c in msgs["PLC_CYCLE"] if c.violation]
    assert flagged and flagged[0].cycle >= 1000
    assert msgs["PLC_CYCLE"][-1].violations == printed


def test_force_and_a_refusal_are_events(tmp_path):
    """Operated through the console of a paced run: a force and its release, and a PARAM_SET
    that Main1 refuses (no parameter request waits) each leave their event in the log."""
    sys.path.insert(0, str(REPO / "tests" / "services"))
    from plc_process import Client, Plc, shipped_table_text
    cfg = tmp_path / "force.cfg"
    cfg.write_text(shipped_table_text("\n[force]\nallow = Main1.status.*\n"))
    log = tmp_path / "ops.lcmlog"
    plc = Plc(tmp_path / "c.sock", "--config", str(cfg), "--emulate", "x20cp1486", "--pace",
              "2", "--record", str(log))
    try:
        c = Client(plc.sock)
        c.send("force Main1.status.at_home 0")
        assert c.line() == "forced Main1.status.at_home"
        c.send("release Main1.status.at_home")
        assert c.line() == "released Main1.status.at_home"
        c.send("param set")
        assert "refused PARAM_REFUSED" in c.line()
        c.close()
    finally:
        out = plc.close()
    assert "service 'lcm'" in out
    msgs, _ = read_log(log)
    forces = [e for e in msgs["PLC_EVENT"] if e.kind == "force"]
    assert [e.code for e in forces] == [1, 0]   # one part forced, then none
    assert forces[0].text.startswith("Main1.status.at_home=FALSE by console:")
    cmds = [e for e in msgs["PLC_EVENT"] if e.kind == "command" and e.code == 9]  # PARAM_SET
    assert len(cmds) == 1 and cmds[0].client == 1 and cmds[0].request == 1
    ans = [e for e in msgs["PLC_EVENT"] if e.kind == "answer" and e.request == 1]
    assert len(ans) == 1 and not ans[0].accepted and ans[0].cycle >= cmds[0].cycle
    assert ans[0].text.startswith("parameter set: no Main1.param_request")


def test_workspace_refusal_is_an_error_event(tmp_path):
    """A MOVE to (1, 1, 1) m, far outside the workspace (MODEL.md: the plate hangs about
    0.65 m below the base, l3 = 0.8 m), is accepted, then refused by Main1's workspace check:
    Main1's message (REASON_WORKSPACE) is an error event of the log."""
    sys.path.insert(0, str(REPO / "tests" / "services"))
    from plc_process import Plc
    log = tmp_path / "ws.lcmlog"
    plc = Plc(tmp_path / "d.sock", "--emulate", "x20cp1486", "--pace", "4", "--record", str(log))
    try:
        script = "motors on\nwait motors_on 10\nhome\nwait at_home 10\nmove 1 1 1 80\nwait answered\n"
        r = subprocess.run([str(PLC), "console", "--socket", plc.sock], input=script,
                           capture_output=True, text=True, timeout=60)
        assert "workspace client=1 request=3 refused WORKSPACE" in r.stdout, r.stdout + r.stderr
    finally:
        plc.close()
    msgs, _ = read_log(log)
    ev = msgs["PLC_EVENT"]
    move = [e for e in ev if e.kind == "command" and e.code == CMD_MOVE]
    errors = [e for e in ev if e.kind == "error"]
    assert len(move) == 1 and errors and errors[0].cycle >= move[0].cycle
    assert errors[0].code == 7   # REASON_WORKSPACE (tasks/main/main1_reason.h)
    assert errors[0].text.startswith("path outside the workspace at (1.000, 1.000, 1.000) m")
