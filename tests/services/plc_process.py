"""plc_process.py -- a `plc run` of the shipped table as a process of its own, and console
clients talking to it over its Unix socket ($PLC_CONSOLE_SOCKET): what the console tests
use to operate a running PLC from outside."""
import os
import pathlib
import re
import signal
import socket
import subprocess
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
PLC = REPO / os.environ.get("BUILD", "build") / "bin" / "plc"


def shipped_table_text(extra=""):
    """tasks/tasks.cfg as text that reads the same from any folder (its cost table named by
    its full path), with extra appended: a copy a test changes without touching the tree."""
    table = (REPO / "tasks" / "tasks.cfg").read_text()
    assert "cost_table = costs.cfg" in table
    return table.replace("cost_table = costs.cfg",
                         f"cost_table = {REPO / 'tasks' / 'costs.cfg'}") + extra


class Plc:
    """plc run [args] with the console on sock; stopped (SIGTERM) by close()."""

    def __init__(self, sock, *args):
        env = dict(os.environ, PLC_CONSOLE_SOCKET=str(sock))
        self.sock = str(sock)
        self.proc = subprocess.Popen([str(PLC), "run", *args], cwd=REPO, env=env,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        deadline = time.monotonic() + 20
        while not os.path.exists(self.sock):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                out = self.close()
                raise AssertionError("plc did not open its console:\n" + out)
            time.sleep(0.05)

    def close(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            out, _ = self.proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, _ = self.proc.communicate()
        return out


class Client:
    """One console connection: lines out, answer lines in."""

    def __init__(self, sock):
        self.s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.s.connect(str(sock))
        self.s.settimeout(30)
        self.buf = b""
        hello = self.line()
        m = re.match(r"plc console: client (\d+)", hello)
        assert m, hello
        self.client = int(m.group(1))

    def line(self):
        while b"\n" not in self.buf:
            data = self.s.recv(4096)
            if not data:
                raise AssertionError("the console closed the connection")
            self.buf += data
        line, self.buf = self.buf.split(b"\n", 1)
        return line.decode()

    def send(self, text):
        self.s.sendall(text.encode() + b"\n")

    def answer(self, text):
        """Send one command; its answer as (request, accepted, code, text)."""
        self.send(text)
        return parse_answer(self.line())

    def status(self):
        self.send("status")
        line = self.line()
        assert line.startswith("status "), line
        fields = dict(f.split("=", 1) for f in line[7:].split(" message=")[0].split())
        fields["message"] = line.split(" message=", 1)[1] if " message=" in line else ""
        return fields

    def wait_status(self, cond, timeout_s, what):
        deadline = time.monotonic() + timeout_s
        while True:
            st = self.status()
            if cond(st):
                return st
            if time.monotonic() > deadline:
                raise AssertionError(f"{what}: not within {timeout_s} s; last {st}")
            time.sleep(0.05)

    def close(self):
        self.s.close()


ANSWER = re.compile(r"(answer|workspace) client=(\d+) request=(\d+) "
                    r"(accepted|ok|refused (\w+): (.*))$")


def parse_answer(line):
    """'answer client=C request=R accepted|refused CODE: text' -> dict."""
    m = ANSWER.match(line)
    assert m, line
    return {"kind": m.group(1), "client": int(m.group(2)), "request": int(m.group(3)),
            "accepted": m.group(4) in ("accepted", "ok"), "code": m.group(5) or "NONE",
            "text": m.group(6) or ""}
