"""What CI checks: `.ci/run` refuses to run without the DEC reasoner corpus (its tests
would skip and CI would pass unchecked), lints with `ruff check`, and Hypothesis is
derandomised when `CI` is set (random locally)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CI_RUN = ROOT / ".ci" / "run"


def test_ci_fails_without_the_shared_corpus(tmp_path: Path) -> None:
    repo = tmp_path / "repo"
    (repo / ".ci").mkdir(parents=True)
    shutil.copy(CI_RUN, repo / ".ci" / "run")
    assert not (tmp_path / "shared").exists()
    proc = subprocess.run(
        ["bash", str(repo / ".ci" / "run")],
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=60,
        env={**os.environ, "CI": "true"},
    )
    assert proc.returncode != 0
    assert "corpus is missing" in proc.stderr
    assert str(repo / ".." / "shared" / "dec-reasoner") in proc.stderr
    assert proc.stdout == ""  # it stopped before installing anything


def test_ci_lints_with_ruff_check() -> None:
    commands = [
        line.strip()
        for line in CI_RUN.read_text().splitlines()
        if not line.lstrip().startswith("#")
    ]
    assert "python -m ruff check ." in commands
    assert commands.index("python -m ruff check .") < commands.index("python -m pytest -q")


def _derandomized(ci: str | None) -> str:
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    if ci is not None:
        env["CI"] = ci
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "tests"), str(ROOT / "src")])
    code = "import conftest\nfrom hypothesis import settings\nprint(settings().derandomize)"
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


def test_hypothesis_is_derandomised_in_ci_only() -> None:
    assert _derandomized("true") == "True"
    assert _derandomized("1") == "True"
    assert _derandomized(None) == "False"
