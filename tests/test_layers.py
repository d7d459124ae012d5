"""The layers of `seecer`, read from the source with `ast`: who may import whom.

    seecer.errors                         the ground floor: imports nothing from seecer
    seecer.source, seecer.stopping        on the ground floor (may import seecer.errors)
    seecer.dec                            the DEC reasoner
    seecer.cpl                            the plan-language front end
    seecer.symex                          symbolic execution (over cpl)
    seecer.verify                         verification (over dec, cpl, symex)
    seecer.report, seecer.api, seecer.cli on top

Every import counts for the layers: at module level, inside functions (lazy imports)
and under `if TYPE_CHECKING:`. The cycle checks read the imports that run: none may close
a circle when a module is imported (module level, not under TYPE_CHECKING, not inside a
function), and no circle may be closed through a lazy import beyond those listed. Each
package's `__init__.py` docstring says the same.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"

SUBPACKAGES = ("dec", "cpl", "symex", "verify", "report")
TOP = ("seecer.api", "seecer.cli", "seecer.cli_args")

#: (importer, imported) edges that break a layer today, each with why it is tolerated.
ALLOWED: dict[tuple[str, str], str] = {}


def _pkg(*names: str) -> tuple[str, ...]:
    return tuple(f"seecer.{n}" for n in names)


#: layer (a module or package) -> the modules and packages it must not import
RULES: dict[str, tuple[str, ...]] = {
    "seecer.errors": ("seecer",),
    "seecer.source": (*_pkg(*SUBPACKAGES), *TOP),
    "seecer.stopping": (*_pkg(*SUBPACKAGES), *TOP),
    "seecer.dec": (*_pkg("cpl", "symex", "verify", "report"), *TOP),
    "seecer.cpl": (*_pkg("dec", "symex", "verify", "report"), *TOP),
    "seecer.symex": (*_pkg("dec", "verify", "report"), *TOP),
    "seecer.verify": (*_pkg("report"), *TOP),
    "seecer.report": TOP,
}


def within(module: str, prefix: str) -> bool:
    """Is `module` the module or package `prefix`, or inside it?"""
    return module == prefix or module.startswith(prefix + ".")


@cache
def modules() -> dict[str, Path]:
    """Every module of src/seecer by dotted name (a package by its own name)."""
    out = {}
    for path in sorted((SRC / "seecer").rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


#: which imports a graph has: every one (the layers), those that run at some point (not
#: under TYPE_CHECKING), or those that run when the module is imported (nor in a function)
MODES = ("all", "run", "load")


def _import_nodes(body: list[ast.stmt], mode: str) -> Iterator[ast.stmt]:
    """The import statements of `body` that `mode` counts."""
    for stmt in body:
        if isinstance(stmt, ast.Import | ast.ImportFrom):
            yield stmt
        elif isinstance(stmt, ast.FunctionDef | ast.AsyncFunctionDef):
            if mode != "load":
                yield from _import_nodes(stmt.body, mode)
        elif isinstance(stmt, ast.If):
            if mode == "all" or not _is_type_checking(stmt.test):
                yield from _import_nodes(stmt.body, mode)
            yield from _import_nodes(stmt.orelse, mode)
        elif isinstance(stmt, ast.Try):
            for block in (stmt.body, *(h.body for h in stmt.handlers), stmt.orelse):
                yield from _import_nodes(block, mode)
            yield from _import_nodes(stmt.finalbody, mode)
        elif isinstance(stmt, ast.ClassDef | ast.With | ast.For | ast.While):
            yield from _import_nodes(stmt.body, mode)
            if isinstance(stmt, ast.For | ast.While):
                yield from _import_nodes(stmt.orelse, mode)


def imports_of(name: str, source: str, *, is_package: bool = False, mode: str = "all") -> set[str]:
    """The seecer modules (or packages) the module `name` with text `source` imports.

    `from P import X` is an import of the module P.X when that is a module, else of P."""
    known = modules()
    package = name if is_package else name.rpartition(".")[0]
    out: set[str] = set()
    for node in _import_nodes(ast.parse(source).body, mode):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
            continue
        assert isinstance(node, ast.ImportFrom)
        base = node.module or ""
        if node.level:
            parts = package.split(".")[: len(package.split(".")) - node.level + 1]
            base = ".".join([*parts, *([node.module] if node.module else [])])
        for alias in node.names:
            sub = f"{base}.{alias.name}"
            out.add(sub if sub in known else base)
    return {m for m in out if within(m, "seecer") and m != name}


@cache
def graph(mode: str) -> dict[str, frozenset[str]]:
    """Module -> the seecer modules it imports, counting the imports `mode` says."""
    return {
        name: frozenset(
            imports_of(
                name,
                path.read_text(encoding="utf-8"),
                is_package=path.name == "__init__.py",
                mode=mode,
            )
        )
        for name, path in modules().items()
    }


# ---------------------------------------------------------------- the reader itself


def test_the_reader_sees_lazy_type_checking_and_relative_imports() -> None:
    source = """
from typing import TYPE_CHECKING
import seecer.errors
from seecer.dec import syntax as st, ir
from seecer.cpl.forms import Form
from . import cnf
from .ground import Grounder
if TYPE_CHECKING:
    from seecer.symex.engine import Engine
def later():
    from seecer.verify.plan import verify_plan
class K:
    from seecer.source import read_source
"""
    everything = imports_of("seecer.dec.fake", source)
    assert everything == {
        "seecer.errors",
        "seecer.dec.syntax",
        "seecer.dec.ir",
        "seecer.cpl.forms",
        "seecer.dec.cnf",
        "seecer.dec.ground",
        "seecer.symex.engine",
        "seecer.verify.plan",
        "seecer.source",
    }
    run = imports_of("seecer.dec.fake", source, mode="run")
    assert run == everything - {"seecer.symex.engine"}
    load = imports_of("seecer.dec.fake", source, mode="load")
    assert load == everything - {"seecer.symex.engine", "seecer.verify.plan"}


def test_every_module_is_read() -> None:
    names = set(modules())
    assert {"seecer", "seecer.errors", "seecer.dec.errors", "seecer.cpl.context"} <= names
    assert all(any(within(n, p) for n in names) for p in _pkg(*SUBPACKAGES))
    assert len(names) > 80


# ---------------------------------------------------------------- the layers


def violations() -> list[tuple[str, str]]:
    """Every (importer, imported) edge that crosses a layer the wrong way."""
    return [
        (name, target)
        for name, imported in sorted(graph("all").items())
        for target in sorted(imported)
        if forbidden(name, target)
    ]


def test_the_ground_floor_imports_nothing_from_seecer() -> None:
    assert graph("all")["seecer.errors"] == frozenset()


@pytest.mark.parametrize("layer", list(RULES))
def test_no_layer_imports_upward(layer: str) -> None:
    bad = [e for e in violations() if within(e[0], layer) and e not in ALLOWED]
    assert bad == [], "\n".join(f"{a} imports {b}" for a, b in bad)


def forbidden(importer: str, imported: str) -> bool:
    """Does a rule forbid `importer` to import `imported`?"""
    return any(
        within(importer, layer) and any(within(imported, f) for f in banned)
        for layer, banned in RULES.items()
    )


def test_the_allowed_edges_are_named_exceptions() -> None:
    """Each allowed edge breaks a rule (else it need not be listed) and says why."""
    assert all(forbidden(a, b) and reason for (a, b), reason in ALLOWED.items())
    assert not forbidden("seecer.verify.plan", "seecer.cpl.expand")
    assert forbidden("seecer.cpl.expand", "seecer.dec.syntax")


@pytest.mark.parametrize("package", _pkg(*SUBPACKAGES))
def test_each_package_says_what_it_may_not_import(package: str) -> None:
    doc = ast.get_docstring(ast.parse(modules()[package].read_text(encoding="utf-8"))) or ""
    said = doc.replace("\n", " ")
    missing = [f for f in RULES[package] if f != "seecer.cli_args" and f"`{f}`" not in said]
    assert "tests/test_layers.py" in said and missing == []


# ---------------------------------------------------------------- cycles


def cycles(g: dict[str, frozenset[str]]) -> list[list[str]]:
    """The strongly connected components of `g` with more than one module (Tarjan),
    and every module that imports itself."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(g.get(v, ())):
            if w not in g:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in g[v]:
                found.append(sorted(component))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return sorted(found)


def test_the_cycle_finder_finds_cycles() -> None:
    g = {
        "a": frozenset({"b"}),
        "b": frozenset({"c"}),
        "c": frozenset({"a"}),
        "d": frozenset({"a"}),
        "e": frozenset({"e"}),
    }
    assert cycles(g) == [["a", "b", "c"], ["e"]]
    assert cycles({"a": frozenset({"b"}), "b": frozenset()}) == []


def _shown(found: list[list[str]]) -> str:
    return "\n".join(" <-> ".join(c) for c in found)


def test_no_import_cycles_between_modules() -> None:
    """Importing any module runs no import of a module still being imported."""
    found = cycles(graph("load"))
    assert found == [], "import cycles:\n" + _shown(found)


#: Circles closed only by an import inside a function (a lazy import), known today.
#: `dec.check` <-> `dec.domain` was one (the domain builder now lives in check.py), and
#: `dec.budget` <-> `dec.ground` (quantifier shapes now live in dec/shapes.py).
LAZY_CYCLES = [
    # interp runs the natives and multiple values; they (and the run-time objects:
    # closures are functions, format directives print) call back into interp
    ["seecer.cpl.interp", "seecer.cpl.lispnatives", "seecer.cpl.lispobjects", "seecer.cpl.mvalues"],
]


def test_no_new_lazy_import_circles() -> None:
    found = cycles(graph("run"))
    new = [c for c in found if c not in LAZY_CYCLES]
    assert new == [], "import cycles through lazy imports:\n" + _shown(new)
