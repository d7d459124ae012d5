"""The verdict of a verification (`seecer sequence`, `seecer verify`) and its exit code."""

from __future__ import annotations

import enum


class Verdict(enum.IntEnum):
    """Ordered as in CrossHair: the worst news first (Unsafe < Unknown < Safe)."""

    UNSAFE = 0
    UNKNOWN = 1
    SAFE = 2

    def __str__(self) -> str:
        """`safe`, `unsafe` or `unknown` (an IntEnum would print its number, and
        `print(verdict)` showing 0 for Unsafe reads like exit code 0, Safe)."""
        return self.label

    def __format__(self, spec: str) -> str:
        return format(self.label, spec)

    @property
    def label(self) -> str:
        return self.name.lower()

    @property
    def title(self) -> str:
        return self.name.capitalize()

    @property
    def exit_code(self) -> int:
        return {Verdict.SAFE: 0, Verdict.UNSAFE: 1, Verdict.UNKNOWN: 3}[self]


__all__ = ["Verdict"]
