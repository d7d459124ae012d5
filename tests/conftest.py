"""Shared test helpers: where the DEC reasoner corpus lives, the conformance summary,
and the Hypothesis profile: random locally, derandomised in CI.

With the `CI` environment variable set (CI runs `.ci/run` with CI=true) the "ci"
profile is loaded: every Hypothesis test draws the same examples on every run (a
seed derived from the test), without the example database, so a CI result can be
reproduced and a red run is not a matter of luck. Locally each run draws new
examples, which is how they find new bugs.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" / "dec-reasoner"

CONFORMANCE: dict[str, bool] = {}

# Hypothesis (6.x, recent) has a built-in "ci" profile of its own; this one is the
# same, registered here so that CI is derandomised whatever Hypothesis version the
# `>=6` requirement installs.
settings.register_profile(
    "ci",
    derandomize=True,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)


def in_ci() -> bool:
    """Is the `CI` environment variable set (to any value, as Hypothesis reads it)?"""
    return "CI" in os.environ


settings.load_profile("ci" if in_ci() else "default")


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
