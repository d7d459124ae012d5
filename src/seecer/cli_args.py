"""What the `seecer` command checks before and around a run.

Usage errors in flags (a negative limit, an unknown solver, a solver that cannot do
what the command needs) are reported as `SeecerError` (exit 2) before any file is
read, so a run never starts with settings it cannot honour. A broken pipe on stdout
(`seecer verify ... | head`) must not change the exit code: the verdict is the
answer, the listing only its explanation.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TextIO

from seecer.errors import SeecerError


@dataclass(frozen=True)
class SolverNeeds:
    """What a command asks of its SAT solver."""

    incremental: bool = False  # clauses added after a solve (model enumeration, scopes)
    assumptions: bool = False  # repeated solves under assumptions on one solver
    interrupt: bool = False  # stopped from another thread (--timeout)


# Solvers whose PySAT bindings lack a capability (checked against python-sat 1.9):
# Kissat is not incremental (adding a clause after a solve aborts in C, and under
# assumptions it answers wrongly); Lingeling aborts on assumptions over literals it
# has eliminated ("lglassume: assuming melted literal"); CaDiCaL, Lingeling,
# CryptoMiniSat and Kissat cannot be interrupted.
_NOT_INCREMENTAL = ("kissat404",)
_NO_ASSUMPTIONS = ("kissat404", "lingeling")
_NO_INTERRUPT = (
    "cadical103",
    "cadical153",
    "cadical195",
    "cadical300",
    "lingeling",
    "cryptosat",
    "kissat404",
)


def solver_family(name: str) -> str | None:
    """PySAT's canonical name for a solver name or alias (`g4` -> `glucose4`), or None."""
    from pysat.solvers import SolverNames

    for family, aliases in vars(SolverNames).items():
        if not family.startswith("_") and isinstance(aliases, tuple) and name in aliases:
            return family
    return None


def check_solver(name: str, needs: SolverNeeds, command: str) -> None:
    """Refuse a solver PySAT does not know, cannot build here, or that lacks a need."""
    from pysat.solvers import SolverNames

    from seecer.dec.backends import check_solver as build_solver

    family = solver_family(name)
    if family is None:
        known = sorted(
            f if f in aliases else aliases[-1]
            for f, aliases in vars(SolverNames).items()
            if not f.startswith("_") and isinstance(aliases, tuple)
        )
        raise SeecerError(f"--solver {name}: no such solver (PySAT knows {', '.join(known)})")
    why = ""
    if needs.incremental and family in _NOT_INCREMENTAL:
        why = "it cannot take clauses after a solve"
    elif needs.assumptions and family in _NO_ASSUMPTIONS:
        why = "it cannot solve incrementally under assumptions"
    elif needs.interrupt and family in _NO_INTERRUPT:
        why = "it cannot be interrupted, which --timeout needs (e.g. --solver glucose4)"
    if why:
        raise SeecerError(f"--solver {name}: `seecer {command}` cannot use it: {why}")
    try:
        build_solver(name)
    except Exception as exc:  # noqa: BLE001 - any failure means "not usable here"
        raise SeecerError(f"--solver {name}: not available in this installation ({exc})") from None


def check_count(flag: str, value: int | None) -> None:
    """A count limit must be 0 or more (None: the flag was not given)."""
    if value is not None and value < 0:
        raise SeecerError(f"{flag} {value}: give 0 or a positive number")


def check_seconds(flag: str, value: float | None) -> None:
    """A time limit must be a finite number of seconds, 0 or more."""
    if value is None:
        return
    if value != value or value in (float("inf"), float("-inf")) or value < 0:
        raise SeecerError(f"{flag} {value}: give 0 or more seconds")


def cap_jobs(jobs: int) -> tuple[int, str | None]:
    """The worker processes for `--jobs N` and a note when N was capped to the cores.

    More workers than cores only add forking and memory (each worker holds the grounded
    session), so N is capped rather than refused; 0 means one per core.
    """
    from seecer.verify.parallel import default_jobs

    if jobs < 0:
        raise SeecerError(f"--jobs {jobs}: give a number of processes (0: one per core)")
    n = default_jobs()
    if jobs == 0:
        return n, None
    if jobs > n:
        return n, f"note: --jobs {jobs} capped to {n}, the cores this process may use"
    return jobs, None


SEARCH_HELP = (
    "the order paths are explored in: dfs (depth-first, the default), bfs (shortest "
    "untried prefix first), random or random:SEED (KLEE's random path, the same order "
    "for the same seed; random is random:0). A search that completes gives the same "
    "verdict and path count in every order; which counterexample comes first may differ "
    "(and so, without --all, the paths run before the search stops). --jobs N>1 and "
    "--cluster search depth-first only: another order is refused (exit 2)"
)


def search_type(text: str) -> str:
    """argparse type of `--search`: the value as given, if it names a strategy
    (else an argparse error, exit 2, naming the accepted forms)."""
    from seecer.symex.strategy import parse_search

    try:
        parse_search(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--search ")) from None
    return text


def check_search(search: str, jobs: int, cluster: bool) -> None:
    """Refuse a search order a split search cannot merge (`--jobs N>1`, `--cluster`)."""
    from seecer.symex.strategy import is_depth_first

    if (jobs > 1 or cluster) and not is_depth_first(search):
        flag = "--cluster" if cluster else f"--jobs {jobs}"
        raise SeecerError(
            f"--search {search}: {flag} searches depth-first only (its tasks are merged "
            "in depth-first order); give --search dfs, or search in one process"
        )


def add_max_instances(parser: argparse.ArgumentParser) -> None:
    """The `--max-instances N` flag of the commands that ground (see dec/budget.py)."""
    from seecer.dec.budget import DEFAULT_MAX_INSTANCES

    parser.add_argument(
        "--max-instances",
        type=int,
        default=DEFAULT_MAX_INSTANCES,
        metavar="N",
        help="refuse (exit 2) a grounding estimated to need more than N instances, "
        f"before it starts (default: {DEFAULT_MAX_INSTANCES:,}; 0: no limit)",
    )


def grounding_limit(args: argparse.Namespace) -> int | None:
    """The grounding bound for a run (None: the command has none, or `0` was given)."""
    return getattr(args, "max_instances", None) or None


# What each command asks of its solver; `--timeout` adds `interrupt` where the
# command interrupts the solver (`sequence`; `verify` checks the deadline between
# solver calls). A command not listed here gets its solver name checked only.
_NEEDS = {
    "dec": SolverNeeds(incremental=True),  # blocking clauses between models
    "sequence": SolverNeeds(incremental=True, assumptions=True),
    "verify": SolverNeeds(incremental=True, assumptions=True),
}
_INTERRUPTED_BY_TIMEOUT = ("sequence",)
_COUNTS = ("models", "max_steps", "max_paths", "max_depth", "max_instances", "jobs")


def validate(args: argparse.Namespace) -> list[str]:
    """Check the parsed flags of any command before it runs; return notes to print.

    Raises `SeecerError` on a usage error. `args.jobs` is replaced by the number of
    worker processes to use (capped to the cores).
    """
    for name in _COUNTS:
        check_count("--" + name.replace("_", "-"), getattr(args, name, None))
    check_seconds("--timeout", getattr(args, "timeout", None))
    notes: list[str] = []
    solver = getattr(args, "solver", None)
    if solver is not None and getattr(args, "backend", "pysat") == "pysat":
        needs = _NEEDS.get(args.command, SolverNeeds())
        if args.command in _INTERRUPTED_BY_TIMEOUT and getattr(args, "timeout", None) is not None:
            needs = SolverNeeds(needs.incremental, needs.assumptions, interrupt=True)
        check_solver(solver, needs, args.command)
    jobs = getattr(args, "jobs", None)
    if isinstance(jobs, int):
        args.jobs, note = cap_jobs(jobs)
        if note:
            notes.append(note)
    return notes


class _PipeSafe(io.TextIOBase):
    """A text stream that drops output once its reader has gone (EPIPE)."""

    def __init__(self, inner: TextIO) -> None:
        self.inner = inner
        self.broken = False

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                self.inner.write(text)
            except BrokenPipeError:
                self._broke()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self.inner.flush()
            except BrokenPipeError:
                self._broke()

    def _broke(self) -> None:
        """Stop writing, and point the file descriptor at /dev/null so that the
        interpreter's final flush does not report the broken pipe either."""
        self.broken = True
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self.inner.fileno())
            os.close(devnull)
        except (OSError, ValueError, io.UnsupportedOperation):
            pass

    def isatty(self) -> bool:
        return self.inner.isatty()

    def fileno(self) -> int:
        return self.inner.fileno()


@contextmanager
def pipe_safe_stdout() -> Iterator[None]:
    """Run a command with stdout that survives its reader closing the pipe."""
    inner = sys.stdout
    guard = _PipeSafe(inner)
    sys.stdout = guard  # type: ignore[assignment]
    try:
        yield
        guard.flush()
    finally:
        if sys.stdout is guard:
            sys.stdout = inner
