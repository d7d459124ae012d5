"""Incremental SAT back ends behind one small interface (`Backend`).

Every SAT call of seecer goes through a back end made by `make_backend`, which
looks the kind up in a registry ("pysat", "z3"; `register_backend` adds one).

`PySatBackend` drives a PySAT solver (CaDiCaL by default): pure Boolean, the
fastest. `Z3Backend` drives a z3 Solver over the same clauses, so the plan
verifier can conjoin constraints over integers and reals with the environment
(`z3_bool` gives the z3 variable of a DIMACS variable); z3 is an optional extra
(`pip install 'seecer[z3]'`). Both answer `solve(assumptions)` with True, False
or None (unknown: budget or interrupt), keep learned clauses between calls, and
report a core over the assumptions. The run's limits are the `budget` attribute
(`seecer.stopping.Budget`, set by the caller): checked before every call, and a
solver that can be interrupted is stopped in flight by its deadline or by a
requested stop (Ctrl-C).
"""

from __future__ import annotations

import atexit
import threading
import weakref
from collections.abc import Callable, Collection, Iterable, Sequence
from typing import Protocol

from pysat.solvers import Solver

from seecer import stopping
from seecer.errors import SeecerError

Z3_MISSING = "--backend z3 needs the z3 solver, which is not installed: pip install 'seecer[z3]'"

_LIVE: weakref.WeakSet = weakref.WeakSet()


@atexit.register
def _close_all() -> None:
    """Free native solvers before interpreter shutdown tears their module down."""
    for backend in list(_LIVE):
        backend.close()


class Backend(Protocol):
    """What seecer asks of an incremental SAT solver over DIMACS literals."""

    name: str
    calls: int  # solve calls so far
    budget: stopping.Budget | None  # the run's limits, set by the caller

    def add_clause(self, clause: Sequence[int]) -> None: ...

    def add_clauses(self, clauses: Iterable[Sequence[int]]) -> None: ...

    def solve(self, assumptions: Sequence[int] = ()) -> bool | None:
        """True, False or None (not decided); raises `stopping.Interrupted` when
        the budget is spent before or during the call."""
        ...

    def true_vars(self) -> set[int]:
        """The variables true in the last model (a copy)."""
        ...

    def model_view(self) -> Collection[int]:
        """The last model's true variables for `v in view` tests (may not copy)."""
        ...

    def core(self) -> list[int]:
        """The assumptions of the last unsatisfiable call that its refutation used."""
        ...

    def interrupt(self) -> None:
        """Make a running call return soon (from another thread); may be a no-op."""
        ...

    def close(self) -> None: ...


class ModelView:
    """`v in view` is True when variable v is true in a DIMACS model list."""

    __slots__ = ("model",)

    def __init__(self, model: list[int]) -> None:
        self.model = model

    def __contains__(self, v: object) -> bool:
        return isinstance(v, int) and 0 < v <= len(self.model) and self.model[v - 1] > 0

    def __iter__(self):
        return (lit for lit in self.model if lit > 0)

    def __len__(self) -> int:
        return sum(1 for lit in self.model if lit > 0)


class PySatBackend:
    """A PySAT solver used incrementally (clauses added between calls)."""

    name = "pysat"

    def __init__(self, solver: str = "cadical153", clauses: Iterable[Sequence[int]] = ()) -> None:
        self.solver_name = solver
        self._s = Solver(name=solver, bootstrap_with=list(clauses))
        self.calls = 0
        # The limits of the run (`seecer.stopping`): checked around every call; a
        # solver that can be interrupted is stopped in flight by the deadline or
        # a requested stop (PySAT's CaDiCaL cannot, in any version of python-sat
        # 1.9: its calls run to the end; `interruptible` asks the solver).
        self.budget: stopping.Budget | None = None
        self.interruptible = interruptible(self._s)
        _LIVE.add(self)

    def add_clause(self, clause: Sequence[int]) -> None:
        self._s.add_clause(list(clause))

    def add_clauses(self, clauses: Iterable[Sequence[int]]) -> None:
        self._s.append_formula([list(c) for c in clauses])

    def solve(self, assumptions: Sequence[int] = ()) -> bool | None:
        """True, False, or None (not decided); raises `stopping.Interrupted` when the
        run's budget is spent before or during the call."""
        self.calls += 1
        budget = self.budget
        if budget is not None:
            budget.check()
        if not self.interruptible:
            return self._s.solve(assumptions=list(assumptions))
        remaining = budget.remaining() if budget is not None else None
        timer = None
        if remaining is not None:
            timer = threading.Timer(max(0.0, remaining), self.interrupt)
            timer.daemon = True
            timer.start()
        try:
            result = self._s.solve_limited(assumptions=list(assumptions), expect_interrupt=True)
        finally:
            if timer is not None:
                timer.cancel()
        self._s.clear_interrupt()
        if result is None:
            why = budget.reason() if budget is not None else stopping.requested()
            if why is not None:
                raise stopping.Interrupted(why)
        return result

    def interrupt(self) -> None:
        """Make a running call return (None) soon; a no-op for solvers that cannot."""
        solver = self._s
        if self.interruptible and solver is not None:
            solver.interrupt()

    def true_vars(self) -> set[int]:
        model = self._s.get_model() or []
        return {lit for lit in model if lit > 0}

    def model_view(self) -> ModelView:
        """The last model as a read-only set of true variables (no copy)."""
        return ModelView(self._s.get_model() or [])

    def core(self) -> list[int]:
        return list(self._s.get_core() or [])

    def close(self) -> None:
        solver, self._s = self._s, None  # type: ignore[assignment]
        if solver is not None:
            solver.delete()  # no longer reachable from interrupt()


def interruptible(solver: Solver) -> bool:
    """Can a call of this PySAT solver be interrupted (CaDiCaL's cannot)?"""
    try:
        solver.interrupt()
    except NotImplementedError:
        return False
    solver.clear_interrupt()
    return True


class Z3Backend:
    """The same interface over z3, which also accepts arbitrary z3 Boolean terms."""

    name = "z3"

    def __init__(self, clauses: Iterable[Sequence[int]] = ()) -> None:
        try:
            import z3
        except ImportError:
            raise SeecerError(Z3_MISSING) from None

        self._z3 = z3
        self._s = z3.Solver()
        self._vars: dict[int, object] = {}
        self._model = None
        self.calls = 0
        self.budget: stopping.Budget | None = None
        for c in clauses:
            self.add_clause(c)

    def z3_bool(self, var: int):
        """The z3 Bool standing for DIMACS variable `var`."""
        b = self._vars.get(var)
        if b is None:
            b = self._z3.Bool(f"v{var}")
            self._vars[var] = b
        return b

    def _lit(self, lit: int):
        b = self.z3_bool(abs(lit))
        return b if lit > 0 else self._z3.Not(b)

    def add_clause(self, clause: Sequence[int]) -> None:
        if not clause:
            self._s.add(self._z3.BoolVal(False))
        elif len(clause) == 1:
            self._s.add(self._lit(clause[0]))
        else:
            self._s.add(self._z3.Or([self._lit(x) for x in clause]))

    def add_clauses(self, clauses: Iterable[Sequence[int]]) -> None:
        for c in clauses:
            self.add_clause(c)

    def add_term(self, term) -> None:
        """Assert any z3 Boolean term (plan constraints over ints/reals)."""
        self._s.add(term)

    def solve(self, assumptions: Sequence[int] = ()) -> bool | None:
        self.calls += 1
        budget = self.budget
        remaining = None
        if budget is not None:
            budget.check()
            remaining = budget.remaining()
        if remaining is not None:
            self._s.set("timeout", max(1, int(remaining * 1000)))
        result = self._s.check(*[self._lit(a) for a in assumptions])
        if result == self._z3.unknown and budget is not None:
            budget.check()
        if result == self._z3.sat:
            self._model = self._s.model()
            return True
        self._model = None
        if result == self._z3.unsat:
            return False
        return None

    def true_vars(self) -> set[int]:
        m = self._model
        if m is None:
            return set()
        out = set()
        for v, b in self._vars.items():
            if self._z3.is_true(m.eval(b, model_completion=True)):
                out.add(v)
        return out

    def model_view(self) -> set[int]:
        return self.true_vars()

    def model(self):
        """The last z3 model (for reading plan variables)."""
        return self._model

    def core(self) -> list[int]:
        names = {str(b): v for v, b in self._vars.items()}
        out = []
        for t in self._s.unsat_core():
            if self._z3.is_not(t):
                out.append(-names[str(t.arg(0))])
            else:
                out.append(names[str(t)])
        return out

    def interrupt(self) -> None:
        """Make a running check return unknown soon."""
        if self._s is not None:
            self._s.ctx.interrupt()

    def close(self) -> None:
        self._s = None  # type: ignore[assignment]


BackendFactory = Callable[[str], Backend]
"""Makes a back end from a PySAT solver name (a back end may ignore it)."""

_REGISTRY: dict[str, BackendFactory] = {
    "pysat": lambda solver: PySatBackend(solver),
    "z3": lambda _solver: Z3Backend(),
}


def register_backend(kind: str, factory: BackendFactory) -> None:
    """Make `make_backend(kind, solver)` call `factory(solver)`."""
    _REGISTRY[kind] = factory


def backend_kinds() -> list[str]:
    """The registered back-end names, sorted."""
    return sorted(_REGISTRY)


def make_backend(kind: str = "pysat", solver: str = "cadical153", watch: bool = True) -> Backend:
    """A new back end of a registered kind ("pysat": PySAT's `solver`; "z3").

    A watched back end is interrupted by a stop requested from outside (Ctrl-C,
    `stopping.request`); `watch=False` is for short one-shot calls that are left
    to finish (a core, the one-shot `dec` reasoner)."""
    factory = _REGISTRY.get(kind)
    if factory is None:
        raise SeecerError(f"unknown back end '{kind}' ({' or '.join(backend_kinds())})")
    backend = factory(solver)
    if watch:
        stopping.watch(backend)
    return backend


def check_solver(name: str, kind: str = "pysat") -> None:
    """Raise what building this solver raises here (an unknown name, a solver not
    built into this installation, z3 missing)."""
    make_backend(kind, name, watch=False).close()
