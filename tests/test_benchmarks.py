"""Smoke test of benchmarks/dec_vs_clingo.py on two tiny problems (no timing asserts)."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys

import pytest
from conftest import ROOT, require_shared

SCRIPT = ROOT / "benchmarks" / "dec_vs_clingo.py"
KEYS = {
    "problem",
    "horizon",
    "seecer_s",
    "clingo_s",
    "ratio",
    "seecer_mb",
    "clingo_mb",
    "variables",
    "clauses",
    "agree",
}


@pytest.fixture
def ecasp():
    if importlib.util.find_spec("clingo") is None:
        pytest.skip("clingo is not installed (bench extra)")
    d = require_shared() / "benchmarks-ecasp"
    if not d.is_dir():
        pytest.skip(f"{d} not found")
    return d


def test_dec_vs_clingo_json_smoke(ecasp):
    proc = subprocess.run(
        [
            sys.executable,
            str(SCRIPT),
            "--json",
            "--only",
            "Yale3",
            "--only",
            "KitchenSink_M5",
            "--ecasp",
            str(ecasp),
            "--timeout",
            "120",
        ],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(proc.stdout)
    assert [r["problem"] for r in rows] == ["KitchenSink_M5", "Yale3"]
    for r in rows:
        assert KEYS <= r.keys()
        assert r["agree"] is True
        assert r["seecer_sat"] is True and r["clingo_sat"] is True
        assert r["horizon"] == r["clingo_horizon"]
        assert r["seecer_s"] > 0 and r["clingo_s"] > 0
        assert r["seecer_mb"] > 0 and r["clingo_mb"] > 0
        assert r["variables"] > 0 and r["clauses"] > 0
    assert {r["problem"]: r["horizon"] for r in rows} == {"KitchenSink_M5": 5, "Yale3": 3}


def test_kitchensink_variants_reproduce_published_files(ecasp):
    """The sweep's scaling rule regenerates KitchenSink_M25/M40 from M40 (up to comments)."""
    sys.path.insert(0, str(ROOT))
    from benchmarks.kitchensink_sweep import SOURCE, params, variant_text

    def norm(text: str) -> list[str]:
        return [
            ln.strip()
            for ln in text.splitlines()
            if ln.strip() and not ln.startswith(";") and "tmpfilerm" not in ln
        ]

    src = (ecasp / SOURCE).read_text()
    for n in (25, 40):
        tapon, h = params(n)
        published = (ecasp / f"KitchenSink_M{n}.e").read_text()
        assert norm(variant_text(src, n, tapon, h)) == norm(published)
