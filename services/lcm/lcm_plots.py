#!/usr/bin/env python3
"""lcm_plots.py -- the thesis' chapter-10 figures (10.7-10.13) and the class-#1 cycle-time
histogram drawn from the LCM logs of the recorder service ([service lcm], services/lcm/).

usage: lcm_plots.py [--types DIR] --out DIR LOG [LOG ...]
       lcm_plots.py [--types DIR] --out DIR --compare NAME LOG LOG [LOG ...]

Each LOG gives LOGNAME-fig10_7-torque.png, -fig10_8-position.png, -fig10_9-speed.png,
-cycle-histogram.png; --compare draws NAME-fig10_13-compare.png from several runs of the same
move. Every PNG carries, in its "Description" text chunk, a JSON summary of the data drawn
(log, cycles, window, extremes) so a test can check it against the log.
"""
import argparse
import json
import os
import sys

AXES = 4
STATE_MOVING, STATE_JOGGING = 2, 4
MOTION = (2, 3, 4, 5)   # MainState: MOVING, REF_CHANGE, JOGGING, STOPPING
FF_NAME = {0: "no feed-forward", 1: "parameter feed-forward", 2: "dynamic models",
           3: "exact model"}
MODEL_NAME = {0: "none", 1: "DynModel1", 2: "DynModel2", 3: "exact", 4: "parameter"}


def load(path):
    """Every cycle_t, event_t and gap_t of the log, in log order."""
    import lcm
    from plc_lcm import cycle_t, event_t, gap_t
    cycles, events, gaps = [], [], []
    log = lcm.EventLog(path, "r")
    for ev in log:
        if ev.channel == "PLC_CYCLE":
            cycles.append(cycle_t.decode(ev.data))
        elif ev.channel == "PLC_EVENT":
            events.append(event_t.decode(ev.data))
        elif ev.channel == "PLC_GAP":
            gaps.append(gap_t.decode(ev.data))
    log.close()
    if not cycles:
        raise SystemExit("lcm_plots: %s: no PLC_CYCLE message" % path)
    return cycles, events, gaps


def motion_window(cycles, before_s=0.02, after_s=0.1):
    """The indices of the last motion (Main1 in STATE_MOVING or STATE_JOGGING), with
    before_s ahead and after_s after it; the whole log when there is none."""
    moving = [i for i, c in enumerate(cycles) if c.main_state in MOTION]
    if not moving:
        return 0, len(cycles)
    end = moving[-1]
    start = end
    while start > 0 and cycles[start - 1].main_state in MOTION:
        start -= 1
    t0, t1 = cycles[start].t_ns - before_s * 1e9, cycles[end].t_ns + after_s * 1e9
    lo = next(i for i, c in enumerate(cycles) if c.t_ns >= t0)
    hi = max(i for i, c in enumerate(cycles) if c.t_ns <= t1) + 1
    return lo, hi


def position_error(w):
    """Per cycle |FK(set angles at the drives) - FK(actual angles)| [m]: the thesis' position
    error, from the motor angles (10.8: "based on the calculation of the angle positions of
    the motor"). The set angle at a drive is the one its position loop compares with the
    actual angle: s_act + lag_error of the same bus cycle (the s_set sent this cycle reaches
    the loop later, and Main1's p_act is one cycle older)."""
    import delta_fk
    out, guess = [], None
    for c in w:
        if not c.gear_ratio[0]:
            out.append(0.0)
            continue
        if guess is None:   # the plate hangs below the base: the closure's lower root
            guess = c.p_act if c.p_act[1] < -0.1 else (0.0, -0.65, 0.0)
        ps = delta_fk.fk([(c.s_act[i] + c.lag_error[i]) / c.gear_ratio[i] for i in range(3)],
                         guess)
        pa = delta_fk.fk([c.s_act[i] / c.gear_ratio[i] for i in range(3)], ps)
        guess = ps
        out.append(float(sum((ps - pa) ** 2) ** 0.5))
    return out


def save(fig, path, summary):
    fig.savefig(path, dpi=90, metadata={"Title": summary["title"],
                                        "Description": json.dumps(summary, sort_keys=True)})
    import matplotlib.pyplot as plt
    plt.close(fig)
    print(path)


def base_summary(log, cycles, lo, hi, title):
    return {"title": title, "log": os.path.abspath(log), "cycles": len(cycles),
            "first_cycle": cycles[lo].cycle, "last_cycle": cycles[hi - 1].cycle,
            "samples": hi - lo}


def fig_torque(log, name, cycles, lo, hi, out):
    """10.7: each model's torque against the drive's torque, per axis (motor side)."""
    import matplotlib.pyplot as plt
    w = cycles[lo:hi]
    t0 = w[0].t_ns
    t = [(c.t_ns - t0) * 1e-9 for c in w]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    title = "%s: model torques and the drive's torque per axis (Fig. 10.7)" % name
    summary = base_summary(log, cycles, lo, hi, title)
    summary["max_abs_torque_drive_nm"] = []
    for a in range(AXES):
        p = ax[a // 2][a % 2]
        drive = [c.torque_drive[a] for c in w]
        p.plot(t, drive, "k-", lw=1.2, label="drive torque")
        p.plot(t, [c.torque_ff[a] for c in w], "C3--", lw=1, label="feed-forward sent")
        for key, flag, label, style in (("tau_dm1", "dm1_valid", "DynModel1", "C0-"),
                                        ("tau_dm2", "dm2_valid", "DynModel2", "C1-"),
                                        ("tau_exact", "exact_valid", "exact model", "C2-")):
            tt = [ti for ti, c in zip(t, w) if getattr(c, flag)]
            if tt:
                p.plot(tt, [getattr(c, key)[a] for c in w if getattr(c, flag)], style,
                       lw=0.8, label=label)
        p.set_title("axis %d" % (a + 1))
        p.set_ylabel("torque [N m] (motor side)")
        p.grid(True, alpha=0.3)
        summary["max_abs_torque_drive_nm"].append(max(abs(v) for v in drive))
    for p in ax[1]:
        p.set_xlabel("time [s] from cycle %d" % w[0].cycle)
    ax[0][0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, os.path.join(out, name + "-fig10_7-torque.png"), summary)


def fig_position(log, name, cycles, lo, hi, out):
    """10.8 / 10.10 / 10.12: the travelling plate's set position and its position error."""
    import matplotlib.pyplot as plt
    w = cycles[lo:hi]
    t0 = w[0].t_ns
    t = [(c.t_ns - t0) * 1e-9 for c in w]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    title = "%s: plate set position and position error (Fig. 10.8, 10.10, 10.12)" % name
    for k, axis in enumerate("xyz"):
        p = ax[k // 2][k % 2]
        p.plot(t, [c.p_set[k] for c in w], "C0-")
        p.set_title("set %s-position" % axis)
        p.set_ylabel("%s [m] in {R}" % axis)
        p.grid(True, alpha=0.3)
    err = position_error(w)
    ax[1][1].plot(t, [e * 1e3 for e in err], "C3-")
    ax[1][1].set_title("position error (from the motor angles)")
    ax[1][1].set_ylabel("|FK(set) - FK(actual)| [mm]")
    ax[1][1].grid(True, alpha=0.3)
    for p in ax[1]:
        p.set_xlabel("time [s] from cycle %d" % w[0].cycle)
    fig.suptitle(title)
    fig.tight_layout()
    summary = base_summary(log, cycles, lo, hi, title)
    summary["max_pos_error_m"] = max(err)
    summary["final_p_set_m"] = list(w[-1].p_set)
    save(fig, os.path.join(out, name + "-fig10_8-position.png"), summary)


def fig_speed(log, name, cycles, lo, hi, out):
    """10.9 / 10.11: the set speed per axis and the angle error (the drives' lag error)."""
    import matplotlib.pyplot as plt
    w = cycles[lo:hi]
    t0 = w[0].t_ns
    t = [(c.t_ns - t0) * 1e-9 for c in w]
    fig, ax = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    title = "%s: set speed per axis and angle error (Fig. 10.9, 10.11)" % name
    for a in range(AXES):
        ax[0].plot(t, [c.dtheta_set[a] for c in w], label="axis %d" % (a + 1))
        ax[1].plot(t, [c.lag_error[a] * 1e3 for c in w], label="axis %d" % (a + 1))
    ax[0].set_ylabel("set speed [rad/s] (arm side)")
    ax[1].set_ylabel("lag error [mrad] (motor side)")
    ax[1].set_xlabel("time [s] from cycle %d" % w[0].cycle)
    for p in ax:
        p.legend(fontsize=8)
        p.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    summary = base_summary(log, cycles, lo, hi, title)
    summary["max_abs_dtheta_set_rad_s"] = [max(abs(c.dtheta_set[a]) for c in w)
                                           for a in range(AXES)]
    summary["max_abs_lag_error_rad"] = [max(abs(c.lag_error[a]) for c in w) for a in range(AXES)]
    save(fig, os.path.join(out, name + "-fig10_9-speed.png"), summary)


def fig_histogram(log, name, cycles, gaps, out):
    """Class #1's cycle time: release to release, over the whole log (a gap's cycles are not
    periods: the releases around a gap are skipped)."""
    import matplotlib.pyplot as plt
    periods = [(b.t_ns - a.t_ns) * 1e-3 for a, b in zip(cycles, cycles[1:])
               if b.cycle == a.cycle + 1]
    fig, ax = plt.subplots(figsize=(8, 5))
    title = "%s: class #1 cycle time, release to release" % name
    ax.hist(periods, bins=50)
    ax.set_xlabel("cycle time [us]")
    ax.set_ylabel("cycles")
    ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    fig.tight_layout()
    summary = base_summary(log, cycles, 0, len(cycles), title)
    summary["periods"] = len(periods)
    summary["min_period_us"] = min(periods) if periods else 0
    summary["max_period_us"] = max(periods) if periods else 0
    summary["gaps"] = len(gaps)
    save(fig, os.path.join(out, name + "-cycle-histogram.png"), summary)


def fig_compare(name, logs, out):
    """10.13: the position error of several runs of the same move, one per feed-forward."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(10, 6))
    title = "%s: position error without and with each feed-forward (Fig. 10.13)" % name
    summary = {"title": title, "runs": []}
    for log in logs:
        cycles, _, _ = load(log)
        lo, hi = motion_window(cycles)
        w = cycles[lo:hi]
        moving = [c for c in w if c.main_state in MOTION]
        ff = moving[0].ff_source if moving else w[0].ff_source
        t0 = w[0].t_ns
        err = position_error(w)
        ax.plot([(c.t_ns - t0) * 1e-9 for c in w], [e * 1e3 for e in err],
                label=FF_NAME.get(ff, "ff %d" % ff))
        summary["runs"].append({"log": os.path.abspath(log), "ff_source": ff,
                                "samples": hi - lo, "max_pos_error_m": max(err)})
    ax.set_xlabel("time [s] from the start of the move")
    ax.set_ylabel("|FK(set) - FK(actual)| [mm] (from the motor angles)")
    ax.legend()
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    fig.tight_layout()
    save(fig, os.path.join(out, name + "-fig10_13-compare.png"), summary)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--types", help="the folder of the generated plc_lcm Python package")
    ap.add_argument("--out", required=True, help="the folder of the PNG files")
    ap.add_argument("--compare", metavar="NAME", help="one Fig. 10.13 of all the logs")
    ap.add_argument("logs", nargs="+")
    a = ap.parse_args(argv)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    if a.types:
        sys.path.insert(0, a.types)
    import matplotlib
    matplotlib.use("Agg")
    os.makedirs(a.out, exist_ok=True)
    for log in a.logs:
        if not os.path.isfile(log):
            raise SystemExit("lcm_plots: %s: no such log" % log)
    if a.compare:
        if len(a.logs) < 2:
            raise SystemExit("lcm_plots: --compare needs two logs or more")
        fig_compare(a.compare, a.logs, a.out)
        return 0
    for log in a.logs:
        name = os.path.splitext(os.path.basename(log))[0]
        cycles, _, gaps = load(log)
        lo, hi = motion_window(cycles)
        fig_torque(log, name, cycles, lo, hi, a.out)
        fig_position(log, name, cycles, lo, hi, a.out)
        fig_speed(log, name, cycles, lo, hi, a.out)
        fig_histogram(log, name, cycles, gaps, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
