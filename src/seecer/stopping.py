"""Stopping a run early, at safe points: the `--timeout` deadline and Ctrl-C.

A stop is never an exception raised at a random point of the program (a
`KeyboardInterrupt` in the middle of a native solver call, or while a solver is
freed, crashed the process). Instead:

- `request(reason)` (the CLI's SIGINT handler) only sets a flag and asks the
  watched native solvers that can be interrupted to return early;
- the code polls `Budget.check()` at safe points (every few hundred evaluation
  steps of the plan interpreter, before and after each solver call, between
  paths), which raises `Interrupted` there;
- the path search catches `Interrupted` and returns what it explored, which the
  verdict reports as incomplete (Unknown, or no verdict for Ctrl-C), never Safe.

`Interrupted` is a `BaseException` so that no `except Exception` on the way
(a branch evaluated for merging, a native that may fail) swallows it.
"""

from __future__ import annotations

import time as _time
import weakref
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

INTERRUPTED = "interrupted"


class Interrupted(BaseException):
    """A run stopped at a safe point; `reason` says why ("timeout after 2 s", ...)."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


_requested: list[str] = []  # the reason of a stop requested from outside (Ctrl-C)
_WATCHED: weakref.WeakSet = weakref.WeakSet()  # solvers to interrupt on request


def request(reason: str = INTERRUPTED) -> None:
    """Ask the running search to stop at its next safe point (signal-handler safe:
    sets a flag and interrupts the watched solvers that support it)."""
    if not _requested:
        _requested.append(reason)
    for backend in list(_WATCHED):
        backend.interrupt()


def requested() -> str | None:
    """The reason of a stop requested from outside, if any."""
    return _requested[0] if _requested else None


def reset() -> None:
    """Forget a requested stop (a new run in the same process, e.g. in tests)."""
    _requested.clear()


def watch(backend: Any) -> None:
    """Interrupt this solver back end (it has `interrupt()`) when a stop is requested."""
    _WATCHED.add(backend)


@dataclass
class Budget:
    """The limits of one run that are checked inside a path: a deadline from
    `timeout` seconds after `start`, a `cancelled()` poll (a `--jobs` parent that
    no longer needs the task), and a stop requested from outside."""

    timeout: float | None = None
    cancelled: Callable[[], bool] | None = None
    start: float = field(default_factory=_time.perf_counter)

    @property
    def deadline(self) -> float | None:
        return None if self.timeout is None else self.start + self.timeout

    def remaining(self) -> float | None:
        """Seconds left before the deadline (None: no deadline)."""
        deadline = self.deadline
        return None if deadline is None else deadline - _time.perf_counter()

    def reason(self) -> str | None:
        """Why the run must stop now (None: it may go on)."""
        if _requested:
            return _requested[0]
        if self.timeout is not None and _time.perf_counter() > self.start + self.timeout:
            return f"timeout after {self.timeout:g} s"
        if self.cancelled is not None and self.cancelled():
            return "cancelled"
        return None

    def check(self) -> None:
        """Raise `Interrupted` if the run must stop."""
        why = self.reason()
        if why is not None:
            raise Interrupted(why)
