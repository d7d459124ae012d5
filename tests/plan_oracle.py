"""A differential oracle for `seecer verify`: run a plan concretely from every initial state.

Independent of the symbolic executor and of the incremental session: initial
states are the one-shot models of the environment at timepoint 0; the plan runs
in the concrete CPL interpreter; after each perform the next state is computed
by one-shot model finding on a generated `.e` file that pins the initial state
and the events so far (the environment must be deterministic: exactly one
model); at the end the properties are checked with `seecer sequence` on the
same pinned file. Only the designator/value conventions (`Mapper`) are shared.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from seecer.cpl.forms import Keyword
from seecer.cpl.interp import Interpreter
from seecer.dec.ir import format_value
from seecer.dec.reasoner import load_domain, run
from seecer.verify.binding import Binding, Mapper
from seecer.verify.plan import load_plan
from seecer.verify.sequence import Verdict, verify_sequence


@dataclass
class OracleRun:
    initial: frozenset[str]
    actions: list[str]
    verdict: Verdict
    failing: list[str]


def _fluent_text(f: tuple) -> str:
    return format_value(f)


class ConcreteWorld:
    """Steps the DEC environment one event at a time from a pinned initial state."""

    def __init__(
        self, env: Path, initial: dict[str, bool], mapper: Mapper, dom, workdir: Path
    ) -> None:
        self.env = env
        self.workdir = workdir
        self.initial = initial
        self.mapper = mapper
        self.dom = dom
        self.events: list[str] = []
        self.returnval = dom.symbols.get("ReturnVal")

    def pinned_file(self, horizon: int) -> Path:
        lines = [f"load {self.env.resolve()}"]
        for f, v in sorted(self.initial.items()):
            lines.append(("" if v else "!") + f"HoldsAt({f},0).")
        for t, e in enumerate(self.events):
            lines.append(f"Happens({e},{t}).")
        lines.append("completion Happens")
        lines.append(f"range time 0 {horizon}")
        tmp = self.workdir / "pinned.e"
        tmp.write_text("\n".join(lines) + "\n")
        return tmp

    def perform(self, designator: dict) -> Any:
        event = self.mapper.event_for(designator, "oracle")
        self.events.append(format_value(event))
        t = len(self.events)
        dom = load_domain(str(self.pinned_file(t)))
        result = run(dom, 2, explain=False)
        assert result.count == 1, f"environment not deterministic after {self.events}"
        model = result.models[0]
        rv = self.returnval
        if rv is None:
            return True
        trues = [f for f in model.true_fluents(t) if f[0] == "ReturnVal"]
        if not rv.arg_sorts:
            return bool(trues)
        assert len(trues) == 1, f"ReturnVal not unique at {t}: {trues}"
        return self.mapper.to_plan(trues[0][1])


class ConcreteInterpreter(Interpreter):
    """The concrete interpreter, reading DEC function tables like the verifier does."""

    def __init__(self, program, world, mapper: Mapper) -> None:
        super().__init__(program, world)
        self.mapper = mapper

    def apply(self, fn, args, span):
        if isinstance(fn, str) and fn not in self.program.functions:
            fb = self.mapper.function_for(fn)
            if fb is not None and any(isinstance(a, Keyword) for a in args):
                return self.mapper.call_function(fb, list(args), fn)
        return super().apply(fn, args, span)


def initial_states(env: Path) -> list[dict[str, bool]]:
    """Every initial state the environment allows: the models at timepoint 0."""
    dom = load_domain(str(env))
    dom.set_range("time", 0, 0)
    result = run(dom, 0, explain=False)
    fluents = [f for f in dom.domain("fluent") if f[0] not in dom.noninertial]
    out = []
    for m in result.models:
        out.append({_fluent_text(f): bool(m.holds(f, 0)) for f in fluents})
    return out


def oracle(
    plan: Path, env: Path, binding: str | None = None, only: list[str] | None = None
) -> list[OracleRun]:
    program = load_plan(str(plan))
    with tempfile.TemporaryDirectory() as tmp:
        return [_run_from(program, env, s0, binding, only, Path(tmp)) for s0 in initial_states(env)]


def _run_from(program, env: Path, s0: dict[str, bool], binding, only, workdir: Path) -> OracleRun:
    """One concrete run of the plan from the initial state s0, then its verdict."""
    dom = load_domain(str(env))
    mapper = Mapper(dom, Binding.load(binding))
    world = ConcreteWorld(env, s0, mapper, dom, workdir)
    ConcreteInterpreter(program, world, mapper).run("main", [])
    pinned = world.pinned_file(len(world.events))
    # The sequence verifier sets the horizon itself and replaces the events.
    text = pinned.read_text().splitlines()
    body = [line for line in text if not line.startswith(("Happens(", "range time", "completion"))]
    seq_file = pinned.with_name("seq.e")
    seq_file.write_text("\n".join(body) + "\n")
    result = verify_sequence(load_domain(str(seq_file)), world.events, only=only)
    failing = [v.property for v in result.violations]
    return OracleRun(
        frozenset(f for f, v in s0.items() if v), list(world.events), result.verdict, failing
    )
