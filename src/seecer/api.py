"""The Python API: verify plans and action sequences, load environments.

    >>> import seecer
    >>> r = seecer.verify_sequence("examples/vacuum/vacuum.e", ["Left", "Clean", ("Right",)])
    >>> print(r.verdict)
    unsafe

The functions return typed reports (`PlanReport`, `SequenceReport`) with a
`verdict` (`Verdict`: `str()` is `safe`/`unsafe`/`unknown`, ordered Unsafe <
Unknown < Safe), the `counterexamples`, the properties with their status, and
`to_json()` (the documented `--json` object), `to_sarif()`, `to_html()` and
`_repr_html_()`, so a notebook shows the HTML report inline. The underlying
result objects are kept as `.result`.

Bad input raises `seecer.SeecerError` (its `span` locates it); an environment
that contradicts the actions raises it too (every property would hold
vacuously), never a Safe report.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from seecer.dec.domain import Domain
from seecer.errors import SeecerError
from seecer.report.view import PropertyRow, ReportView
from seecer.verify.sequence import Verdict

PathLike = str | os.PathLike


def load_domain(path: PathLike, include_dirs: Sequence[PathLike] = ()) -> Domain:
    """Read a `.e` environment with its `load`s and check it.

    `include_dirs` are searched by `load` after the including file's own
    directory (the CLI's `-I`)."""
    from seecer.dec.reasoner import load_domain as _load

    return _load(str(path), [str(d) for d in include_dirs])


@dataclass
class _Report:
    """What plan and sequence reports share."""

    view: ReportView

    @property
    def verdict(self) -> Verdict:
        return Verdict[self.view.verdict.upper()]

    @property
    def properties(self) -> list[PropertyRow]:
        """Every checked property with its status: holds, fails or unknown."""
        return self.view.properties

    @property
    def failing(self) -> list[str]:
        """The names of the properties a counterexample shows failing."""
        return [p.name for p in self.view.properties if p.status == "fails"]

    @property
    def exit_code(self) -> int:
        """The CLI's exit code for this verdict (0 Safe, 1 Unsafe, 3 Unknown)."""
        return self.verdict.exit_code

    def to_html(self) -> str:
        """The self-contained HTML report (as `--html` writes it)."""
        from seecer.report.html import render_html

        return render_html(self.view)

    def _repr_html_(self) -> str:
        return self.to_html()

    def to_sarif(self) -> dict:
        """The SARIF 2.1.0 log (as `--format sarif` prints it)."""
        from seecer.report.sarif import sarif_log

        return sarif_log(self.view, self.exit_code)

    def __str__(self) -> str:
        return f"{self.verdict.title}: {self.view.headline}"


@dataclass
class PlanReport(_Report):
    """The report of `verify_plan`; `result` is the `seecer.verify.plan.PlanResult`."""

    result: Any = None

    @property
    def counterexamples(self) -> list[Any]:
        """`PlanCounterexample`s: the model, the violations, the path and the actions."""
        return list(self.result.counterexamples)

    @property
    def paths(self) -> int:
        return self.result.paths

    def to_json(self) -> dict:
        """The `seecer verify --json` object (docs/json.md)."""
        from seecer.report import json

        return json.plan(self.result)

    def to_text(self) -> str:
        """The text report (as `seecer verify` prints it)."""
        from seecer.report import text

        return text.plan(self.result)


@dataclass
class SequenceReport(_Report):
    """The report of `verify_sequence`; `result` is the `SequenceResult`."""

    result: Any = None

    @property
    def counterexamples(self) -> list[Any]:
        """`Counterexample`s: a model and the properties that fail in it."""
        return list(self.result.counterexamples)

    def to_json(self) -> dict:
        """The `seecer sequence --json` object (docs/json.md)."""
        from seecer.report import json

        return json.sequence(self.result)

    def to_text(self) -> str:
        """The text report (as `seecer sequence` prints it)."""
        from seecer.report import text

        return text.sequence(self.result)


def _domain(env: PathLike | Domain, include_dirs: Sequence[PathLike]) -> tuple[Domain, str]:
    if isinstance(env, Domain):
        return env, env.files[0] if env.files else ""
    return load_domain(env, include_dirs), str(env)


def verify_sequence(
    env: PathLike | Domain,
    actions: Iterable[str | Sequence[Any]],
    *,
    only: Sequence[str] | None = None,
    solver: str = "glucose4",
    timeout: float | None = None,
    include_dirs: Sequence[PathLike] = (),
) -> SequenceReport:
    """Check a fixed sequence of actions against the environment's properties.

    `env` is a `.e` path or a loaded `Domain` (not modified); each action is a
    ground event as text (`"PickUp(Robot1, Cup)"`) or a tuple
    (`("PickUp", "Robot1", "Cup")`). Every property that can fail gets a
    counterexample. Raises `SeecerError` on bad input or when the environment
    contradicts the sequence."""
    from seecer.report.view import from_sequence
    from seecer.verify.sequence import verify_sequence as _verify

    dom, _ = _domain(env, include_dirs)
    result = _verify(dom, list(actions), only=only, solver=solver, timeout=timeout)
    return SequenceReport(from_sequence(result, domain=dom), result)


def verify_plan(
    plan: PathLike,
    env: PathLike | Domain,
    *,
    entry: str = "main",
    inputs: dict[str, str] | None = None,
    binding: PathLike | None = None,
    only: Sequence[str] | None = None,
    all: bool = False,
    max_steps: int | None = None,
    max_paths: int | None = None,
    max_depth: int | None = None,
    timeout: float | None = None,
    backend: str = "pysat",
    solver: str = "cadical153",
    jobs: int = 1,
    merge: bool = True,
    merge_assignments: bool = True,
    merge_all: bool = False,
    include_dirs: Sequence[PathLike] = (),
    search: str = "dfs",
) -> PlanReport:
    """Verify a CPL plan (a `.lisp` path) against an environment by symbolic execution.

    `env` is a `.e` path or a loaded `Domain` (which the run changes: load one per
    run). `inputs` gives the entry function's parameters (`{"room": "room"}`: a
    sort, symbolic; or a constant). `binding` is a TOML binding; by default the
    `binding.toml` beside the environment file, if there is one (as the CLI does).
    Limits left at None take the CLI's defaults; a limit that cuts the search
    gives Unknown, never Safe. `all=True` collects every counterexample.
    `search` is the order of the path search (`dfs`, `bfs`, `random[:SEED]`, as
    `seecer verify --search`; depth-first only with `jobs` > 1)."""
    from seecer.report.view import from_plan
    from seecer.verify.binding import Binding
    from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan

    dom, env_path = _domain(env, include_dirs)
    options = PlanOptions(entry=entry, inputs=dict(inputs or {}), only=list(only) if only else None)
    options.all = all
    for name, value in (
        ("max_steps", max_steps),
        ("max_paths", max_paths),
        ("max_depth", max_depth),
    ):
        if value is not None:
            setattr(options, name, value)
    options.timeout, options.backend, options.solver = timeout, backend, solver
    options.jobs, options.merge = jobs, merge
    options.merge_assignments, options.merge_all = merge_assignments, merge_all
    options.search = _search(search, jobs)
    if binding is None and env_path:
        beside = Path(env_path).resolve().parent / "binding.toml"
        binding = beside if beside.exists() else None
    program = load_plan(str(plan))
    verifier = PlanVerifier(
        program,
        dom,
        Binding.load(str(binding) if binding is not None else None),
        options,
        domain_path=env_path,
    )
    result = verifier.run()
    if result.inconsistency is not None:
        raise SeecerError(plan_inconsistency_message(result.inconsistency))
    return PlanReport(from_plan(result, str(plan), env_path or None), result)


def _search(search: str, jobs: int) -> str:
    """A `search` value checked as `seecer verify --search` checks it (SeecerError)."""
    from seecer.cli_args import check_search
    from seecer.symex.strategy import parse_search

    try:
        parse_search(search)
    except ValueError as exc:
        raise SeecerError(str(exc)) from None
    check_search(search, jobs, cluster=False)
    return search


def plan_inconsistency_message(inconsistency: dict) -> str:
    """Why a plan's path proves nothing: the environment contradicts its actions."""
    actions = inconsistency.get("actions") or {}
    shown = "; ".join(f"{t}: {', '.join(evs)}" for t, evs in actions.items()) or "none"
    core = inconsistency.get("core") or []
    lines = "".join(f"\n  {c}" for c in core)
    return (
        f"the environment contradicts the plan's actions at timepoint "
        f"{inconsistency['time']} (actions {shown}): every property would hold vacuously"
        + (f"; these sentences clash:{lines}" if core else "")
    )


__all__ = [
    "PlanReport",
    "SequenceReport",
    "Verdict",
    "load_domain",
    "verify_plan",
    "verify_sequence",
]
