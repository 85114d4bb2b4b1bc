"""test_layouts.py -- the measured cost table and the layouts (issue 9 item 7): the shipped
tables read tasks/costs.cfg; the emulated cost of a program is its measured instructions x
ns_per_instruction; `plc check` prints the worst-case demand of each class (its programs +
the higher classes released within one cycle) and warns, exit 0, for a layout that does not
fit the target, and not for the thesis layout; a bad cost table is refused with its file
and line; `plc config` writes the table's entries out and reads them back."""
import json
import math
import os
import pathlib
import re
import subprocess

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = REPO / os.environ.get("BUILD", "build")
PLC = BUILD / "bin" / "plc"


def plc(*args, cwd=REPO):
    return subprocess.run([str(PLC), *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def cost_table():
    """PROGRAM -> instructions of tasks/costs.cfg, read here independently of the C parser."""
    table, section = {}, None
    for line in (REPO / "tasks" / "costs.cfg").read_text().splitlines():
        line = re.split(r"[#;]", line, maxsplit=1)[0].strip()
        if line.startswith("["):
            section = line
        elif "=" in line:
            assert section == "[instructions]"
            key, value = (s.strip() for s in line.split("=", 1))
            table[key] = int(value)
    return table


def class_programs(cfg, n):
    progs, in_class = [], False
    for line in (REPO / cfg).read_text().splitlines():
        line = re.split(r"[#;]", line, maxsplit=1)[0].strip()
        if line.startswith("["):
            in_class = line == f"[class {n}]"
        elif in_class and line.startswith("programs"):
            progs += [p for p in re.split(r"[,\s]+", line.split("=", 1)[1]) if p]
    return progs


def test_cost_table_covers_every_cyclic_program_of_both_layouts():
    table = cost_table()
    for cfg in ("tasks/tasks.cfg", "tasks/tasks-class1.cfg"):
        progs = [p for n in range(1, 9) for p in class_programs(cfg, n)]
        missing = [p for p in progs if p not in table]
        assert missing == [], f"{cfg}: no measured cost for {missing}"
        # AxisConfig has no cyclic part (init only): 0; every other program runs code.
        assert all(table[p] > 0 for p in progs if p != "AxisConfig")


def demand_lines(out):
    """class -> (own us, demand us, cycle us) from plc check's worst-case lines."""
    unit = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
    def us(s):
        v, u = s.split()
        return float(v) * unit[u]
    found = {}
    for m in re.finditer(r"Cyclic #(\d) - \[([\d.]+ \w+)\]: own ([\d.]+ \w+), demand ([\d.]+ \w+)", out):
        found[int(m.group(1))] = (us(m.group(3)), us(m.group(4)), us(m.group(2)))
    return found


def test_thesis_layout_fits_and_its_demand_comes_from_the_table():
    r = plc("check", "--config", "tasks/tasks.cfg")
    assert r.returncode == 0, r.stderr
    assert "warning" not in r.stderr, r.stderr
    d = demand_lines(r.stdout)
    table = cost_table()
    npi = 1.5  # [system] ns_per_instruction of tasks.cfg: the X20CP1486's calibrated constant
    own1 = sum(table.get(p, 0) for p in class_programs("tasks/tasks.cfg", 1)) * npi / 1000
    own3 = sum(table[p] for p in class_programs("tasks/tasks.cfg", 3)) * npi / 1000
    # Rounding: each program's cost rounds to 1 ns, the print to 4-5 digits: 0.1 % covers it.
    assert math.isclose(d[1][0], own1, rel_tol=1e-3)
    assert math.isclose(d[1][1], own1, rel_tol=1e-3)           # nothing above class #1
    # class #3 (3.2 ms): class #1 is released 8 times within one of its cycles
    assert math.isclose(d[3][1], own3 + 8 * own1, rel_tol=1e-3)
    for n, (own, demand, cycle) in d.items():
        assert demand <= cycle, f"class #{n}: {demand} us > {cycle} us"


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


LAYOUT = """[system]
tick = 0.4 ms
ns_per_instruction = 1.5
cost_table = costs.cfg
[class 1]
cycle = 0.4 ms
tolerance = 0.4 ms
programs = Fast
[class 3]
cycle = 3.2 ms
tolerance = 3.2 ms
programs = Slow
"""


def test_a_layout_that_does_not_fit_is_warned_before_it_runs(tmp_path):
    # Fast: 200 us (133,334 x 1.5 ns) fits its 0.4 ms cycle; Slow: 1.5 ms, but within its
    # 3.2 ms cycle class #1 takes 8 x 200 us = 1.6 ms more: 3.1 ms fits. Slow at 1.8 ms
    # (1,200,000 instructions) needs 3.4 ms > 3.2 ms: warned, exit 0.
    write(tmp_path, "costs.cfg", "[instructions]\nFast = 133334\nSlow = 1000000\nOther = 5\n")
    cfg = write(tmp_path, "fits.cfg", LAYOUT)
    r = plc("check", "--config", str(cfg), "--stub-missing")
    assert r.returncode == 0 and "warning" not in r.stderr, r.stderr
    write(tmp_path, "costs.cfg", "[instructions]\nFast = 133334\nSlow = 1200000\n")
    r = plc("check", "--config", str(cfg), "--stub-missing")
    assert r.returncode == 0, r.stderr
    warnings = [l for l in r.stderr.splitlines() if "warning" in l]
    assert len(warnings) == 1 and "task class #3 does not fit" in warnings[0], r.stderr
    assert "exceeds its cycle 3.2 ms" in warnings[0]
    # class #1 itself over its cycle: 300 us + 150 us
    write(tmp_path, "costs.cfg", "[instructions]\nFast = 300000\nSlow = 10\n")
    r = plc("check", "--config", str(cfg), "--stub-missing")
    assert "task class #1 does not fit" in r.stderr and r.returncode == 0


def test_the_emulator_charges_instructions_times_ns_per_instruction(tmp_path):
    write(tmp_path, "costs.cfg", "[instructions]\nFast = 1000\nSlow = 20000\n")
    cfg = write(tmp_path, "l.cfg", LAYOUT + "[program Slow]\ncost = 7 us\n")
    prof = tmp_path / "p.json"
    r = plc("run", "--config", str(cfg), "--stub-missing", "--emulate", "x20cp1486",
            "--cycles", "20", "--quiet", "--profile", str(prof))
    assert r.returncode == 0, r.stderr
    p = json.loads(prof.read_text())
    net = {g["name"]: g["net_us"] for c in p["classes"] for g in c["programs"]}
    assert math.isclose(net["Fast"]["max"], 1.5, abs_tol=1e-3)   # 1000 x 1.5 ns
    assert math.isclose(net["Slow"]["max"], 7.0, abs_tol=1e-3)   # its own cost wins


def test_plc_config_writes_the_entries_and_reads_them_back(tmp_path):
    write(tmp_path, "costs.cfg", "[instructions]\nFast = 1234\n")
    cfg = write(tmp_path, "l.cfg", LAYOUT)
    env = dict(os.environ, PLC_CONFIG=str(cfg))
    r = subprocess.run([str(PLC), "config"], cwd=REPO, env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "[program Fast]\ninstructions = 1234\n" in r.stdout
    assert "cost_table" not in r.stdout       # written out, so the copy stands alone
    again = write(tmp_path, "again.cfg", r.stdout)
    r2 = plc("check", "--config", str(again), "--stub-missing")
    assert r2.returncode == 0, r2.stderr
    assert "own 1.851 us" in r2.stdout or "own 1851 ns" in r2.stdout, r2.stdout


def test_a_bad_cost_table_is_refused_with_its_file_and_line(tmp_path):
    cfg = write(tmp_path, "l.cfg", LAYOUT)
    r = plc("check", "--config", str(cfg), "--stub-missing")      # no costs.cfg beside it
    assert r.returncode == 1 and "cost_table" in r.stderr and "cannot open" in r.stderr
    write(tmp_path, "costs.cfg", "[instructions]\nFast = 12\nSlow = many\n")
    r = plc("check", "--config", str(cfg), "--stub-missing")
    assert r.returncode == 1
    assert re.search(r"costs\.cfg:3: bad cost table line 'Slow = many'", r.stderr), r.stderr
    write(tmp_path, "costs.cfg", "[costs]\nFast = 12\n")
    r = plc("check", "--config", str(cfg), "--stub-missing")
    assert r.returncode == 1 and "costs.cfg:2: unknown section [costs]" in r.stderr, r.stderr
    r = plc("check", "--config", str(write(tmp_path, "m.cfg", LAYOUT + "[program Fast]\ninstructions = -3\n")),
            "--stub-missing")
    assert r.returncode == 1 and "bad instructions '-3'" in r.stderr, r.stderr
