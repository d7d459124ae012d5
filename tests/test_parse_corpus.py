"""Every `.e` file of the DEC reasoner distribution parses (loads are not expanded)."""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.dec.parser import parse_file

CORPUS = Path(__file__).resolve().parents[1].parent / "shared" / "dec-reasoner"
SUBDIRS = ("examples", "benchmarks-ecasp")

if not CORPUS.is_dir():
    pytest.skip(f"DEC reasoner corpus not found at {CORPUS}", allow_module_level=True)

FILES = sorted(p for sub in SUBDIRS for p in (CORPUS / sub).rglob("*.e"))


def test_corpus_is_present() -> None:
    assert len(FILES) >= 100


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(CORPUS)) for p in FILES])
def test_parses(path: Path) -> None:
    source = parse_file(path)
    assert source.statements
