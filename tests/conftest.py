"""Shared test helpers: where the DEC reasoner corpus lives, and the conformance summary."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" / "dec-reasoner"

CONFORMANCE: dict[str, bool] = {}


def require_shared() -> Path:
    """The shared DEC reasoner corpus, or skip with a clear message."""
    if not SHARED.is_dir():
        pytest.skip(f"shared DEC reasoner corpus not found at {SHARED}")
    return SHARED


def pytest_terminal_summary(terminalreporter, exitstatus, config) -> None:
    if CONFORMANCE:
        ok = sum(CONFORMANCE.values())
        terminalreporter.write_line(
            f"DEC reasoner conformance: {ok}/{len(CONFORMANCE)} shipped examples "
            "give the expected models"
        )
        bad = sorted(k for k, v in CONFORMANCE.items() if not v)
        for name in bad:
            terminalreporter.write_line(f"  not conforming: {name}")
