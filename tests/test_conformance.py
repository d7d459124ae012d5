"""Every runnable example shipped with the DEC reasoner gives its expected models.

Counts must match `examples/list` (10 means at least 10); for single-model
examples the timepoint sections of the listing must equal the reasoner's `.txt`
and every atom of its P section must have the same value in our model.
"""

from __future__ import annotations

import pytest
from conformance import check, expected_examples
from conftest import CONFORMANCE, SHARED

EXAMPLES = expected_examples() if (SHARED / "examples" / "list").exists() else []


def test_corpus_present() -> None:
    if not EXAMPLES:
        pytest.skip(f"shared DEC reasoner corpus not found at {SHARED}")
    assert len(EXAMPLES) == 99


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.file for e in EXAMPLES])
def test_example(example) -> None:
    ok, message, _seconds, _vars, _clauses = check(example)
    CONFORMANCE[example.file] = ok
    assert ok, message
