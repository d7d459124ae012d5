"""benchmarks/mutation.py finds its mutants correctly (the mutation run itself is
not part of the suite: too slow). Each mutant changes one node's text only, compiles,
and differs from every other; sampling is reproducible and covers every module;
the eight bugs of issue 17 name modules the script knows."""

from __future__ import annotations

import ast
import importlib.util
import sys

from conftest import ROOT

_spec = importlib.util.spec_from_file_location("mutation", ROOT / "benchmarks" / "mutation.py")
assert _spec is not None and _spec.loader is not None
mutation = importlib.util.module_from_spec(_spec)
sys.modules["mutation"] = mutation  # dataclasses look their module up by name
_spec.loader.exec_module(mutation)


def test_mutants_change_one_node_and_compile() -> None:
    module = "symex/merge.py"
    source = (mutation.PACKAGE / module).read_text()
    found = mutation.mutants_of(module)
    assert {m.operator for m in found} >= {"compare", "boolop", "not", "condition", "statement"}
    texts = set()
    for m in found:
        mutated = m.apply(source)
        ast.parse(mutated)
        texts.add(mutated)
        # Everything before the mutated line and after its end is untouched.
        before, after = source.splitlines(), mutated.splitlines()
        assert before[: m.line - 1] == after[: m.line - 1]
        tail = len(before) - m.end_line
        assert tail == 0 or before[-tail:] == after[-tail:]
    assert len(texts) == len(found)


def test_operators_do_what_they_say() -> None:
    module = "symex/merge.py"
    source = (mutation.PACKAGE / module).read_text()
    shown = {m.operator: m.shown(source) for m in mutation.mutants_of(module)}
    old, new = shown["statement"]
    assert new == "pass" and old != "pass"
    old, new = shown["condition"]
    assert new.startswith(("if (not", "elif (not", "while (not"))


def test_sampling_is_seeded_and_covers_every_module() -> None:
    modules = ["symex/merge.py", "symex/values.py", "symex/knowledge.py"]  # small: quick
    a = mutation.sample(modules, 2, seed=5)
    assert a == mutation.sample(modules, 2, seed=5)
    assert [m.module for m in a[: len(modules)]] == modules
    assert a != mutation.sample(modules, 2, seed=6)


def test_known_bugs_name_known_modules() -> None:
    assert len(mutation.KNOWN) == 8
    for _what, module, old, new in mutation.KNOWN:
        assert module in mutation.TESTS
        assert old != new
