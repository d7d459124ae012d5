"""The reference corpus: small domains with the DEC reasoner's model counts.

Each file in tests/dec_reference/ starts with `; DEC reasoner count: N` and says
how N follows from the rules of the DEC reasoner's encoder (decreasoner.c:
completion per ground clause, instances out of range dropped, the frame axioms
of encoding 2 or DEC.e's of encoding 3) and grammar (decreasoner.py). seecer
must list exactly N models for each.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from seecer.dec.reasoner import load_domain, run
from seecer.dec.session import Session
from seecer.report.json import model as model_json

CORPUS = Path(__file__).parent / "dec_reference"
FILES = sorted(CORPUS.glob("*.e"))
HEADER = re.compile(r"\A; DEC reasoner count: (\d+)\n((?:;.*\n)+)")


def stated(path: Path) -> tuple[int, str]:
    """The stated count and its derivation (the comment lines after it)."""
    m = HEADER.match(path.read_text(encoding="utf-8"))
    assert m, f"{path.name}: no `; DEC reasoner count: N` header"
    return int(m.group(1)), m.group(2)


def test_corpus_is_large_and_explained():
    assert len(FILES) >= 60
    for path in FILES:
        _, how = stated(path)
        assert len(how.strip("; \n")) > 20, f"{path.name}: no derivation"


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_reference_count(path: Path):
    count, _ = stated(path)
    result = run(load_domain(str(path), []), 0, explain=False)
    assert result.exhausted
    assert result.count == count


def _key(model) -> tuple:
    j = model_json(model)
    return (
        tuple(sorted((k, tuple(v)) for k, v in j["fluents"].items())),
        tuple(sorted((k, tuple(v)) for k, v in j["happens"].items())),
        tuple(j["atoms"]),
    )


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_session_has_the_models_of_the_one_shot_encoding(path: Path):
    """The incremental Session (layer by layer) and the one-shot Encoder agree."""
    one_shot = run(load_domain(str(path), []), 0, explain=False)
    dom = load_domain(str(path), [])
    session = Session(dom, horizon=dom.ranges["time"][1])
    models, exhausted = session.models(0)
    assert exhausted
    assert {_key(m) for m in models} == {_key(m) for m in one_shot.models}


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_session_at_every_horizon(path: Path):
    """Moving a Session's horizon down and up gives the one-shot models of each horizon."""
    dom = load_domain(str(path), [])
    tmin, tmax = dom.ranges["time"]
    session = Session(dom)
    for h in [tmax, tmin, *range(tmin, tmax + 1)]:
        session.set_horizon(h)
        models, exhausted = session.models(0)
        expected_dom = load_domain(str(path), [])
        expected_dom.set_range("time", tmin, h)
        expected = run(expected_dom, 0, explain=False)
        assert exhausted and expected.exhausted
        assert {_key(m) for m in models} == {_key(m) for m in expected.models}, f"horizon {h}"


def test_chains_warn_and_parentheses_do_not():
    chained = load_domain(str(CORPUS / "chain_implication.e"), [])
    assert len(chained.warnings) == 1
    assert "chain read left to right" in chained.warnings[0]
    assert ":10:" in chained.warnings[0]  # the line of the sentence
    assert load_domain(str(CORPUS / "parenthesised_right.e"), []).warnings == []
