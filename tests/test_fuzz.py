"""Fuzzing the `seecer` commands with mutated copies of the shipped examples (issue 10).

Hypothesis mutates the small shipped inputs (examples/vacuum: `.e`, `.lisp`; the
supermarket binding `.toml`) with byte flips, deletions, duplications, line splices,
deep nesting and huge numbers, and runs `dec`, `sequence`, `verify` (and `check`, when
the installed seecer has it) on them. Every run must end with exit 0, 1, 2 or 3;
exit 2 must name the file it blames (`file:line:col:`, or at least the file);
nothing may print a traceback or an internal error; and the run must stay within
a time and a memory limit.

Each run is a child process with its own limits (`resource.setrlimit`, as a
`preexec_fn` would set them): forked from the test process, which has imported
seecer already, so a run costs its own work instead of an interpreter start-up
(about 1 s here under load), and a few hundred runs fit in CI. A few runs also go
through a real `python -m seecer.cli` subprocess, to cover the entry point itself.

Plans are not mutated with deep nesting, integers over 4,300 digits or huge floats:
those crash or hang the Lisp reader (`cpl/reader.py`, rewritten for issue 13); the
reader's limits (deep nesting, huge numbers) are also pinned by the tests at the end.
"""

from __future__ import annotations

import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

# What a run imports lazily is imported (and the formula parser built) once here, so
# that each forked run pays only for its own work.
import seecer.dec.reasoner  # noqa: F401
import seecer.dec.report  # noqa: F401
import seecer.report.json  # noqa: F401
import seecer.report.text  # noqa: F401
import seecer.verify.plan  # noqa: F401
import seecer.verify.sequence  # noqa: F401
from seecer.cli import main
from seecer.dec.parser import _lark

_lark()

ROOT = Path(__file__).resolve().parents[1]
VACUUM = ROOT / "examples" / "vacuum"
ENV = VACUUM / "vacuum.e"
PLAN_ENV = VACUUM / "vacuum_plan.e"
PLANS = sorted(VACUUM.glob("*.lisp"))
BINDING = ROOT / "examples" / "supermarket" / "binding.toml"

WALL_SECONDS = 30  # per run, then the child is killed and the run is a hang
CPU_SECONDS = 20
MEMORY_BYTES = 3 << 30  # address space; the CLI's worker thread reserves a 512 MB stack
EXAMPLES = int(os.environ.get("SEECER_FUZZ_EXAMPLES", "50"))  # per target

# Low limits keep every run short; they are part of what is fuzzed (Unknown is fine).
SEQUENCE_FLAGS = ["Left", "Clean", "Right", "Clean", "--timeout", "5", "--solver", "glucose4"]
VERIFY_FLAGS = ["--max-steps", "5000", "--max-paths", "40", "--max-depth", "30", "--timeout", "5"]

LOCATED = re.compile(r"^\S+:[0-9]+:[0-9]+: ", re.MULTILINE)


# ---------------------------------------------------------------- running one input


def _child(argv: list[str], out: int, err: int) -> None:
    """In the forked child: limits, output to files, run the command, exit with its code."""
    code = 99
    try:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))
        resource.setrlimit(resource.RLIMIT_CPU, (CPU_SECONDS, CPU_SECONDS + 1))
        os.dup2(out, 1)
        os.dup2(err, 2)
        sys.stdout = open(1, "w", closefd=False)  # noqa: SIM115 - the child exits below
        sys.stderr = open(2, "w", closefd=False)  # noqa: SIM115
        code = main(argv)
    except BaseException:  # noqa: BLE001 - reported through the exit code and stderr
        import traceback

        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def run_forked(argv: list[str], wall: float = WALL_SECONDS) -> tuple[int | str, str]:
    """Run `seecer ARGV` in a forked child with limits: (exit code or what killed it,
    stderr then stdout: `check` lists its problems on stdout)."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        pid = os.fork()
        if pid == 0:
            _child(argv, out.fileno(), err.fileno())
        deadline = time.monotonic() + wall
        status = None
        while status is None:
            done, code = os.waitpid(pid, os.WNOHANG)
            if done:
                status = code
            elif time.monotonic() > deadline:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                return "hang", _read(err) + _read(out)
            else:
                time.sleep(0.005)
        text = _read(err) + _read(out)
    if os.WIFSIGNALED(status):
        return signal.Signals(os.WTERMSIG(status)).name, text
    return os.WEXITSTATUS(status), text


def run_subprocess(argv: list[str]) -> tuple[int | str, str]:
    """Run `python -m seecer.cli ARGV` with the same limits set in preexec_fn."""

    def limits() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))
        resource.setrlimit(resource.RLIMIT_CPU, (CPU_SECONDS, CPU_SECONDS + 1))

    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "seecer.cli", *argv],
            capture_output=True,
            text=True,
            errors="replace",
            timeout=WALL_SECONDS + 30,  # interpreter start-up on a loaded machine
            preexec_fn=limits,
            env=env,
        )
    except subprocess.TimeoutExpired as exc:
        return "hang", str(exc.stderr or "")
    if proc.returncode < 0:
        return signal.Signals(-proc.returncode).name, proc.stderr + proc.stdout
    return proc.returncode, proc.stderr + proc.stdout


def _read(f) -> str:
    f.seek(0)
    return f.read().decode("utf-8", "replace")


def check_run(argv: list[str], mutated: Path, runner=run_forked) -> None:
    """The contract of every run (see the module docstring)."""
    code, err = runner(argv)
    log = os.environ.get("SEECER_FUZZ_LOG")  # one line per run, to see what the fuzzer hits
    if log:
        with open(log, "a", encoding="utf-8") as fh:
            last = err.strip().splitlines()[-1:] or [""]
            fh.write(f"{argv[0]}\t{code}\t{last[0][:300]}\n")
    shown = err[-3000:]
    assert code in (0, 1, 2, 3), f"{argv}: ended with {code}\n{shown}"
    assert "Traceback" not in err, f"{argv}: traceback\n{shown}"
    assert "internal error" not in err, f"{argv}: internal error\n{shown}"
    if code == 2:
        assert LOCATED.search(err) or mutated.name in err, f"{argv}: unlocated error\n{shown}"


# ---------------------------------------------------------------- mutations

Draw = Callable[[st.SearchStrategy], object]
NESTING = (b"(", b"!", b"[", b"{", b"-", b"(progn ")
NUMBERS = (b"9" * 19, b"9" * 5000, b"-" + b"9" * 4400, b"1e999999999", b"0.000001", b"-0")


def _pos(draw: Draw, data: bytearray) -> int:
    return draw(st.integers(0, len(data)))  # type: ignore[return-value]


def flip(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    if data:
        i = draw(st.integers(0, len(data) - 1))
        data[i] = draw(st.integers(0, 255))  # type: ignore[call-overload]
    return data


def delete(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    i = _pos(draw, data)
    del data[i : i + draw(st.integers(1, 60))]  # type: ignore[operator]
    return data


def duplicate(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    i = _pos(draw, data)
    data[i:i] = data[i : i + draw(st.integers(1, 200))]  # type: ignore[operator]
    return data


def splice_lines(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    """Move a line, or insert a line of another example (a `.e` into a plan, ...)."""
    lines = bytes(data).split(b"\n")
    source = donor.split(b"\n") if draw(st.booleans()) else lines
    line = source[draw(st.integers(0, len(source) - 1))]  # type: ignore[index]
    lines.insert(draw(st.integers(0, len(lines))), line)  # type: ignore[arg-type]
    if draw(st.booleans()) and len(lines) > 1:
        del lines[draw(st.integers(0, len(lines) - 1))]  # type: ignore[arg-type]
    return bytearray(b"\n".join(lines))


def nest(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    opener = draw(st.sampled_from(NESTING))
    depth = draw(st.sampled_from((3, 300, 100_000)))
    i = _pos(draw, data)
    data[i:i] = opener * depth  # type: ignore[operator]
    return data


def big_number(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    number = draw(st.sampled_from(NUMBERS[:1] if plan else NUMBERS))
    i = _pos(draw, data)
    data[i:i] = number  # type: ignore[index]
    return data


def replace_number(draw: Draw, data: bytearray, donor: bytes, plan: bool) -> bytearray:
    """Replace an existing number (a range bound, a pose coordinate, a time)."""
    spots = [m.span() for m in re.finditer(rb"[0-9]+", bytes(data))]
    if not spots:
        return data
    start, end = draw(st.sampled_from(spots))
    numbers = (b"0", b"-1", b"100000", b"99999999999999999999", b"1000")
    data[start:end] = draw(st.sampled_from(numbers))  # type: ignore[index]
    return data


ALL_OPS = (flip, delete, duplicate, splice_lines, nest, big_number, replace_number)
PLAN_OPS = ALL_OPS  # the Lisp reader's limits are also pinned by the tests at the end


@st.composite
def mutation(draw: Draw, seed: bytes, donor: bytes, plan: bool = False) -> bytes:
    data = bytearray(seed)
    ops = PLAN_OPS if plan else ALL_OPS
    for _ in range(draw(st.integers(1, 3))):  # type: ignore[call-overload]
        op = draw(st.sampled_from(ops))
        data = op(draw, data, donor, plan)  # type: ignore[operator]
    return bytes(data)


FUZZ = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def write(directory: Path, name: str, data: bytes) -> Path:
    path = directory / name
    path.write_bytes(data)
    return path


# ---------------------------------------------------------------- targets

ENV_TEXT = ENV.read_bytes()
PLAN_ENV_TEXT = PLAN_ENV.read_bytes()
PLAN_TEXT = (VACUUM / "vacuum.lisp").read_bytes()
BINDING_TEXT = BINDING.read_bytes()


# `seecer dec` needs a horizon: vacuum.e gets one (sequence sets it from the actions).
DEC_SEEDS = (
    (ROOT / "examples" / "dec" / "robot_delivery.e").read_bytes(),
    ENV_TEXT + (b"range time 0 3\nHappens(Left(), 0).\n"),
)


@FUZZ
@given(data=st.data())
def test_fuzz_dec(data) -> None:
    seed = data.draw(st.sampled_from(DEC_SEEDS))
    mutated = data.draw(mutation(seed, PLAN_ENV_TEXT))
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp), "mutant.e", mutated)
        check_run(["dec", str(path), "--models", "3"], path)


@FUZZ
@given(data=mutation(ENV_TEXT, PLAN_ENV_TEXT))
def test_fuzz_sequence(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp), "mutant.e", data)
        check_run(["sequence", str(path), *SEQUENCE_FLAGS], path)


@FUZZ
@given(data=st.data())
def test_fuzz_verify_plan(data) -> None:
    seed = data.draw(st.sampled_from(PLANS)).read_bytes()
    mutated = data.draw(mutation(seed, PLAN_ENV_TEXT, plan=True))
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp), "mutant.lisp", mutated)
        check_run(["verify", str(path), "--env", str(PLAN_ENV), *VERIFY_FLAGS], path)


@FUZZ
@given(data=mutation(PLAN_ENV_TEXT, ENV_TEXT))
def test_fuzz_verify_env(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp), "mutant.e", data)
        plan = str(VACUUM / "vacuum.lisp")
        check_run(["verify", plan, "--env", str(path), *VERIFY_FLAGS], path)


@FUZZ
@given(data=mutation(BINDING_TEXT, BINDING_TEXT))
def test_fuzz_verify_binding(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp), "mutant.toml", data)
        plan = str(VACUUM / "vacuum.lisp")
        argv = ["verify", plan, "--env", str(PLAN_ENV), "--binding", str(path), *VERIFY_FLAGS]
        check_run(argv, path)


def _check_argv() -> Callable[[Path], list[str]] | None:
    """How to call `seecer check PLAN...` (issue 13) on a plan, if this seecer has it."""
    code, _err = run_forked(["check", "--help"])
    if code != 0:
        return None
    return lambda path: ["check", str(path)]


@pytest.fixture(scope="module")
def check_command() -> Callable[[Path], list[str]]:
    argv = _check_argv()
    if argv is None:
        pytest.skip("`seecer check` is not available in this version")
    return argv


@settings(FUZZ, max_examples=EXAMPLES // 2)
@given(data=st.data())
def test_fuzz_check(check_command, data) -> None:
    seed = data.draw(st.sampled_from(PLANS)).read_bytes()
    mutated = data.draw(mutation(seed, PLAN_ENV_TEXT, plan=True))
    with tempfile.TemporaryDirectory() as tmp:
        path = write(Path(tmp), "mutant.lisp", mutated)
        check_run(check_command(path), path)


def test_fuzzed_inputs_through_the_real_entry_point(tmp_path: Path) -> None:
    """A few mutants through `python -m seecer.cli` (exit codes, interpreter shutdown)."""
    cases = [
        ("dec", "mutant.e", ENV_TEXT.replace(b"range room 1 2", b"range room 1 " + b"9" * 30)),
        ("dec", "mutant.e", ENV_TEXT + b"[time] " + b"!" * 100_000 + b"HoldsAt(Dirty(1),time).\n"),
        ("verify", "mutant.lisp", PLAN_TEXT.replace(b"(defun", b"(defun (", 1)),
        ("verify", "mutant.toml", BINDING_TEXT.replace(b"[-1.5, 1.0, 0.0]", b"[inf, 1, 2]")),
    ]
    for command, name, data in cases:
        path = write(tmp_path, name, data)
        if command == "dec":
            argv = ["dec", str(path)]
        elif name.endswith(".lisp"):
            argv = ["verify", str(path), "--env", str(PLAN_ENV)]
        else:
            plan = str(VACUUM / "vacuum.lisp")
            argv = ["verify", plan, "--env", str(PLAN_ENV), "--binding", str(path)]
        code, err = run_subprocess(argv)
        assert code == 2, (argv, code, err)
        assert "Traceback" not in err and str(path) in err, err


# ---------------------------------------------------------------- the reader's limits


@pytest.mark.parametrize("opener", [b"(", b"(progn "])
def test_reader_deep_nesting_is_a_located_error(tmp_path: Path, opener: bytes) -> None:
    path = write(tmp_path, "deep.lisp", b"(defun main () " + opener * 100_000 + b"1)\n")
    code, err = run_forked(["verify", str(path), "--env", str(PLAN_ENV)], wall=5)
    assert code == 2 and str(path) in err and "Traceback" not in err, (code, err)


def test_reader_huge_exponent_is_a_located_error(tmp_path: Path) -> None:
    path = write(tmp_path, "float.lisp", b"(defun main () 1e999999999)\n")
    code, err = run_forked(["verify", str(path), "--env", str(PLAN_ENV)], wall=5)
    assert code == 2 and str(path) in err, (code, err)


def test_reader_huge_integer_is_a_located_error(tmp_path: Path) -> None:
    path = write(tmp_path, "int.lisp", b"(defun main () " + b"9" * 5000 + b")\n")
    code, err = run_forked(["verify", str(path), "--env", str(PLAN_ENV)], wall=10)
    assert code == 2 and str(path) in err and "internal error" not in err, (code, err)
