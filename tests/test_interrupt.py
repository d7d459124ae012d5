"""Stopping a run: `--timeout` inside a path and inside a SAT call, and Ctrl-C.

Each run is a subprocess in its own session (process group), so that a SIGINT
can go to the whole group as a terminal's Ctrl-C does, or to the main process
only (`kill -INT`). After it ends no process of the group may be left over.
The subprocess timeouts only guard against hangs (without the fix these runs
never end); nothing here asserts how long a run takes.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
SUPER = ROOT / "examples" / "supermarket"

ENV = """\
load foundations/Root.e
load foundations/EC.e
sort place
place A, B
fluent ReturnVal(place)
fluent Seen()
event Look()
[time] Initiates(Look(), Seen(), time).
safety Fine: [time] HoldsAt(Seen(), time) | !HoldsAt(Seen(), time).
"""

# Never ends by itself: a loop without a perform (and 10^9 steps allowed).
SPIN = """\
(defun main ()
  (let ((x 0))
    (loop (setf x (+ x 1)))))
"""

# Branches on six symbolic inputs (64 paths, split into tasks for --jobs), then
# spins on every path.
BRANCHY = """\
(defun step (v)
  (if (eq v :a)
      (exe:perform (desig:a motion (type look)))
      (exe:perform (desig:a motion (type look)))))

(defun main (a b c d e f)
  (dolist (v (list a b c d e f))
    (step v))
  (let ((x 0))
    (loop (setf x (+ x 1)))))
"""
INPUTS = [arg for name in "abcdef" for arg in ("--input", f"{name}=place")]


def pigeonhole(pigeons: int) -> str:
    """An environment whose first SAT call is very hard (pigeons into one hole fewer)."""
    ps = ", ".join(f"P{i}" for i in range(pigeons))
    hs = ", ".join(f"H{i}" for i in range(pigeons - 1))
    return (
        "load foundations/Root.e\nload foundations/EC.e\n"
        f"sort pigeon\nsort hole\npigeon {ps}\nhole {hs}\n"
        "fluent In(pigeon, hole)\nfluent Seen()\nevent Look()\n"
        "[pigeon] {hole} HoldsAt(In(pigeon, hole), 0).\n"
        "[pigeon1, pigeon2, hole] HoldsAt(In(pigeon1, hole), 0) & "
        "HoldsAt(In(pigeon2, hole), 0) -> pigeon1 = pigeon2.\n"
        "safety Fine: [time] HoldsAt(Seen(), time) | !HoldsAt(Seen(), time).\n"
    )


def seecer(*args: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(SRC))
    return subprocess.Popen(
        [sys.executable, "-m", "seecer.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
    )


def group_gone(pgid: int) -> bool:
    """No process of the group is left (waiting a little for zombies to be reaped)."""
    for _ in range(50):
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def interrupt(proc: subprocess.Popen, whole_group: bool, after: float) -> tuple[int, str, str]:
    time.sleep(after)
    assert proc.poll() is None, proc.communicate()
    if whole_group:
        os.killpg(proc.pid, signal.SIGINT)
    else:
        os.kill(proc.pid, signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert group_gone(proc.pid)
    return proc.returncode, out, err


@pytest.fixture
def files(tmp_path: Path) -> Path:
    (tmp_path / "look.e").write_text(ENV)
    (tmp_path / "spin.lisp").write_text(SPIN)
    (tmp_path / "branchy.lisp").write_text(BRANCHY)
    return tmp_path


def test_timeout_stops_a_path_without_performs(files: Path) -> None:
    proc = seecer(
        "verify", str(files / "spin.lisp"), "--env", str(files / "look.e"),
        "--timeout", "1", "--max-steps", "1000000000",
    )  # fmt: skip
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 3, err
    assert "unknown because: timeout after 1 s (0 paths explored, stopped inside path 1" in out


def test_timeout_interrupts_a_sat_call(files: Path) -> None:
    (files / "php.e").write_text(pigeonhole(12))
    proc = seecer(
        "verify", str(files / "spin.lisp"), "--env", str(files / "php.e"),
        "--timeout", "1", "--solver", "glucose4",
    )  # fmt: skip
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 3, err
    assert "unknown because: timeout after 1 s (0 paths explored)" in out


def test_timeout_stops_jobs_workers(files: Path) -> None:
    proc = seecer(
        "verify", str(files / "branchy.lisp"), "--env", str(files / "look.e"),
        "--timeout", "2", "--max-steps", "1000000000", "--jobs", "2", *INPUTS,
    )  # fmt: skip
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 3, err
    assert "unknown because: timeout after 2 s" in out
    assert group_gone(proc.pid)


@pytest.mark.parametrize("whole_group", [True, False], ids=["ctrl-c", "kill-main"])
def test_ctrl_c_on_verify(files: Path, whole_group: bool) -> None:
    proc = seecer(
        "verify", str(files / "spin.lisp"), "--env", str(files / "look.e"),
        "--max-steps", "1000000000",
    )  # fmt: skip
    code, out, err = interrupt(proc, whole_group, after=2.0)
    assert code == 130, (out, err)
    assert "Traceback" not in out + err
    assert out.startswith("Interrupted: no verdict")
    assert "paths: 0 explored" in out


@pytest.mark.parametrize("whole_group", [True, False], ids=["ctrl-c", "kill-main"])
def test_ctrl_c_on_verify_with_jobs(files: Path, whole_group: bool) -> None:
    proc = seecer(
        "verify", str(files / "branchy.lisp"), "--env", str(files / "look.e"),
        "--max-steps", "1000000000", "--jobs", "2", *INPUTS,
    )  # fmt: skip
    code, out, err = interrupt(proc, whole_group, after=4.0)
    assert code == 130, (out, err)
    assert "Traceback" not in out + err and "fatal error" not in out + err
    assert out.startswith("Interrupted: no verdict")


def test_ctrl_c_on_sequence(files: Path) -> None:
    """A long sequence (grounding 2,000 timepoints): the run has no safe point
    there, so it exits 130 once the grace period is over."""
    actions = ["Going(DetectionPose)", "Going(TablePose)"] * 1000
    # (about 7.8 million instances of one sentence: over the default --max-instances)
    proc = seecer("sequence", str(SUPER / "shopping.e"), *actions, "--max-instances", "0")
    code, out, err = interrupt(proc, True, after=2.0)
    assert code == 130, (out, err)
    assert "Traceback" not in out + err
    assert "seecer: interrupted" in err


def test_ctrl_c_interrupts_a_sequence_sat_call(files: Path) -> None:
    """glucose4 (the default of `sequence`) is interrupted in its call: the
    summary is printed, no verdict claimed."""
    (files / "php.e").write_text(pigeonhole(12))
    proc = seecer("sequence", str(files / "php.e"), "Look")
    code, out, err = interrupt(proc, True, after=3.0)
    assert code == 130, (out, err)
    assert "Traceback" not in out + err
    assert "Unknown: interrupted (Ctrl-C)" in out


def test_a_second_ctrl_c_exits_at_once(files: Path) -> None:
    (files / "php.e").write_text(pigeonhole(13) + "range time 0 0\n")
    proc = seecer("dec", str(files / "php.e"))  # CaDiCaL: its call cannot be interrupted
    time.sleep(1.5)
    os.killpg(proc.pid, signal.SIGINT)
    time.sleep(0.3)
    code, out, err = interrupt(proc, True, after=0.0)
    # ended by the second SIGINT itself (the solver call holds the interpreter
    # lock, so no Python handler could run), or by the handler
    assert code in (130, -signal.SIGINT), (out, err)
    assert "Traceback" not in out + err
