"""A small concrete evaluator of the core language: the test oracle for the symbolic executor.

`run(program, entry, args, world)` evaluates `entry` and returns a `Trace`.  Performs are
sent to the `World`, which decides their results (or raises `CplFailure`).  `par` runs its
children one after another, but each child starts at the par's step: performs of
different children that happen at the same point share a step index.  `pursue` runs its
first child only (it finishes first when run sequentially).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from seecer.cpl import core as c
from seecer.cpl.errors import CplError, NotModelled, StepLimit
from seecer.cpl.forms import Keyword, Symbol
from seecer.cpl.mvalues import values_of
from seecer.cpl.natives import NATIVES, NativeError, lisp_list, truthy
from seecer.cpl.values import (
    FLUENT_OPERATORS,
    DesignatorValue,
    Failure,
    FluentNet,
    condition_isa,
    from_plain,
    is_fluent,
    lisp_text,
)
from seecer.errors import Span


class World(Protocol):
    """The environment: executes a performed designator and returns its result."""

    def perform(self, designator: dict[str, Any]) -> Any: ...


class CplFailure(Exception):
    """A plan failure in flight (`cpl:fail`, or raised by a `World`)."""

    def __init__(self, failure: Failure) -> None:
        super().__init__(failure.type)
        self.failure = failure


@dataclass(frozen=True)
class Performed:
    """One perform: the designator as plain data and its step index."""

    designator: dict[str, Any]
    step: int


@dataclass
class Trace:
    """What a run did: performs, printed text, and the result or the escaping failure."""

    performs: list[Performed] = field(default_factory=list)
    prints: list[str] = field(default_factory=list)
    result: Any = None
    failure: Failure | None = None
    steps: int = 0

    @property
    def designators(self) -> list[dict[str, Any]]:
        """The performed designators in order."""
        return [p.designator for p in self.performs]


@dataclass
class Closure:
    """A lambda value with its defining environment."""

    params: c.Params
    body: c.Expr
    env: Env


@dataclass(frozen=True)
class FunctionValue:
    """`#'name`."""

    name: str


class Env:
    """A frame of local variables; lookups fall back to the parent, then globals."""

    __slots__ = ("vars", "parent")

    def __init__(self, parent: Env | None = None) -> None:
        self.vars: dict[str, Any] = {}
        self.parent = parent

    def find(self, name: str) -> Env | None:
        env: Env | None = self
        while env is not None:
            if name in env.vars:
                return env
            env = env.parent
        return None


class _Return(Exception):
    def __init__(self, token: object, value: Any, values: tuple | None = None) -> None:
        self.token = token
        self.value = value
        self.values = (value,) if values is None else values


class _Retry(Exception):
    def __init__(self, token: object) -> None:
        self.token = token


#: Deepest nesting of function calls a run may reach (each costs Python stack).
MAX_CALL_DEPTH = 5_000


def run(
    program: c.Program,
    entry: str,
    args: Sequence[Any],
    world: World,
    max_steps: int = 100_000,
) -> Trace:
    """Run `entry(*args)`; an escaping plan failure is recorded in `Trace.failure`."""
    return Interpreter(program, world, max_steps).run(entry, args)


@dataclass
class _Watch:
    """A `c.Monitored` running: its node, its monitors' fluents and its env."""

    node: c.Monitored
    fluents: tuple[Any, ...]
    env: Env


class _Ended(Exception):
    """A wait-for monitor found its fluent true: the watched code ends."""

    def __init__(self, watch: _Watch) -> None:
        super().__init__("wait-for ended")
        self.watch = watch


class Interpreter:
    """Evaluates core expressions; one instance per run."""

    def __init__(self, program: c.Program, world: World, max_steps: int = 100_000) -> None:
        self.program = program
        self.world = world
        self.max_steps = max_steps
        self.globals: dict[str, Any] = {}
        self.trace = Trace()
        self.clock = 0
        self.depth = 0  # calls in progress (bounded: deep recursion is a StepLimit)
        # Called every POLL_STEPS evaluation steps (a deadline, Ctrl-C: may raise).
        self.poll: Callable[[], None] | None = None
        self._check_at = min(max_steps, POLL_STEPS)
        # The whenever / wait-for monitors of the code running (see `_monitored`): each
        # with its fluents' values and its env; none while one of them fires.
        self._monitors: list[_Watch] = []
        self.dispatch: dict[type, Callable[[Any, Env], Any]] = {
            c.Const: lambda e, env: e.value,
            c.VarRef: self._var,
            c.SetVar: self._set,
            c.If: self._if,
            c.Seq: lambda e, env: self._seq(e.exprs, env),
            c.Let: self._let,
            c.Lambda: lambda e, env: Closure(e.params, e.body, env),
            c.FunctionRef: lambda e, env: FunctionValue(e.name),
            c.Call: self._call,
            c.Block: self._block,
            c.ReturnFrom: self._return_from,
            c.Loop: self._loop,
            c.Designator: self._designator,
            c.Perform: self._perform_watched,
            c.Monitored: self._monitored,
            c.Par: self._par,
            c.SeqPlan: lambda e, env: self._seq(e.children, env),
            c.Pursue: self._pursue,
            c.TryInOrder: self._try_in_order,
            c.WithFailureHandling: self._wfh,
            c.Retry: self._retry,
            c.Fail: self._fail,
            c.Print: self._print,
            c.Apply: self._apply,
            c.Values: lambda e, env: (self.values_of(e, env) or (None,))[0],
            c.MultipleValueList: lambda e, env: lisp_list(self.values_of(e.expr, env)),
            c.UnwindProtect: self._unwind_protect,
        }

    def run(self, entry: str, args: Sequence[Any]) -> Trace:
        name = entry.upper()
        if name not in self.program.functions:
            raise CplError(f"no function {name} in the program")
        try:
            for g in self.program.globals:
                if g.kind != "defvar" or g.name not in self.globals:
                    self.globals[g.name] = self.eval(g.init, Env())
            self.trace.result = self.apply(name, list(args), None)
        except CplFailure as failure:
            self.trace.failure = failure.failure
        return self.trace

    # ------------------------------------------------------------ core
    def eval(self, e: c.Expr, env: Env) -> Any:
        self.trace.steps += 1
        if self.trace.steps > self._check_at:
            self._checkpoint(e)
        return self.dispatch[type(e)](e, env)

    def _checkpoint(self, e: c.Expr) -> None:
        """The step limit, and every POLL_STEPS steps the `poll` hook."""
        steps = self.trace.steps
        if steps > self.max_steps:
            raise StepLimit(f"more than {self.max_steps} evaluation steps", e.span)
        if self.poll is not None:
            self.poll()
        self._check_at = min(self.max_steps, steps + POLL_STEPS)

    def _seq(self, exprs: Sequence[c.Expr], env: Env) -> Any:
        value = None
        for x in exprs:
            value = self.eval(x, env)
        return value

    def _var(self, e: c.VarRef, env: Env) -> Any:
        frame = env.find(e.name)
        if frame is not None:
            return frame.vars[e.name]
        if e.name in self.globals:
            return self.globals[e.name]
        raise CplError(f"unbound variable {e.name}", e.span)

    def _set(self, e: c.SetVar, env: Env) -> Any:
        value = self.eval(e.expr, env)
        frame = env.find(e.name)
        if frame is not None:
            frame.vars[e.name] = value
        else:
            self.globals[e.name] = value
        return value

    def _if(self, e: c.If, env: Env) -> Any:
        branch = e.then if truthy(self.eval(e.test, env)) else e.else_
        return self.eval(branch, env)

    def concrete(self, value: Any, span: Span | None) -> Any:
        """The value itself (the symbolic interpreter decides symbolic parts here)."""
        return value

    def _truthy(self, value: Any, span: Span | None) -> bool:
        """Whether a test value is true (the symbolic interpreter may split here)."""
        return truthy(value)

    def values_of(self, e: c.Expr, env: Env) -> tuple:
        """Every value `e` returns (`values` reaches its caller through the tail
        positions: progn, let, if, block and return-from, function bodies)."""
        return values_of(self, e, env)

    def _apply(self, e: c.Apply, env: Env) -> Any:
        fn, args = self.apply_args(e, env)
        return self.apply(fn, args, e.span)

    def apply_args(self, e: c.Apply, env: Env) -> tuple[Any, list[Any]]:
        """The function and the spread argument list of an `Apply`."""
        fn = self.eval(e.fn, env)
        args = [self.eval(a, env) for a in e.args]
        spread = args.pop() if args else None
        if spread is not None and not isinstance(spread, tuple):  # a symbolic list
            spread = self.concrete(spread, e.span)
        if spread is not None and not isinstance(spread, tuple):
            raise CplError(f"APPLY: the last argument is not a list: {lisp_text(spread)}", e.span)
        return fn, args + list(spread or ())

    def _unwind_protect(self, e: c.UnwindProtect, env: Env) -> Any:
        # Only exits of the plan language run the cleanup: a step limit, or the
        # search abandoning a path, leaves nothing to clean up.
        try:
            value = self.eval(e.body, env)
        except (_Return, _Retry, CplFailure):
            self.eval(e.cleanup, env)
            raise
        self.eval(e.cleanup, env)
        return value

    def _let(self, e: c.Let, env: Env) -> Any:
        inner = Env(env)
        for name, init in e.bindings:
            inner.vars[name] = self.eval(init, inner)
        return self.eval(e.body, inner)

    def _block(self, e: c.Block, env: Env) -> Any:
        token = object()
        inner = Env(env)
        inner.vars[_block_key(e.name)] = token
        try:
            return self.eval(e.body, inner)
        except _Return as ret:
            if ret.token is token:
                return ret.value
            raise

    def _return_from(self, e: c.ReturnFrom, env: Env) -> Any:
        values = self.values_of(e.value, env)
        frame = env.find(_block_key(e.name))
        if frame is None:
            raise CplError(f"no block {e.name or 'NIL'} to return from", e.span)
        raise _Return(frame.vars[_block_key(e.name)], values[0] if values else None, values)

    def _loop(self, e: c.Loop, env: Env) -> Any:
        while truthy(self.eval(e.test, env)):
            self.eval(e.body, env)
            self.eval(e.step, env)
        return None

    # ------------------------------------------------------------ calls
    def _call(self, e: c.Call, env: Env) -> Any:
        args = [self.eval(a, env) for a in e.args]
        fn = e.fn if isinstance(e.fn, str) else self.eval(e.fn, env)
        return self.apply(fn, args, e.span)

    def apply(self, fn: Any, args: list[Any], span: Span | None) -> Any:
        """Apply a function name, `FunctionValue` or `Closure` to argument values
        (a quoted symbol names its global function, as in `(funcall 'f x)`)."""
        if isinstance(fn, FunctionValue | Symbol):
            fn = fn.name
        if isinstance(fn, str):
            if fn in self.program.functions:
                f = self.program.functions[fn]
                return self._invoke(fn, f.params, f.body, Env(), args, span)
            if fn in FLUENT_OPERATORS and any(is_fluent(a) for a in args):
                return FluentNet(fn, tuple(args))  # CPL's operators on fluents
            if fn == "VALUE" and len(args) == 1 and isinstance(args[0], FluentNet):
                net = args[0]
                values = [self.apply("VALUE", [a], span) for a in net.args]
                return self.apply(net.fn, values, span)
            if fn in NATIVES:
                try:
                    return NATIVES[fn](*args)
                except (NativeError, TypeError) as exc:
                    raise CplError(f"{fn}: {exc}", span) from exc
                except NotModelled as exc:  # a native that cuts the path: located here
                    exc.locate(span)
                    raise
            raise CplError(f"unknown function {fn}", span)
        if isinstance(fn, Closure):
            return self._invoke("LAMBDA", fn.params, fn.body, fn.env, args, span)
        raise CplError(f"not a function: {lisp_text(fn)}", span)

    def _invoke(
        self,
        name: str,
        params: c.Params,
        body: c.Expr,
        env: Env,
        args: list[Any],
        span: Span | None,
    ) -> Any:
        frame = self.frame(name, params, env, args, span)
        if self.depth >= MAX_CALL_DEPTH:
            limit = StepLimit(
                f"calls nested deeper than {MAX_CALL_DEPTH} (unbounded recursion?) in {name}", span
            )
            limit.cut = (f"with calls nested deeper than {MAX_CALL_DEPTH} in {name}", "")
            raise limit
        self.depth += 1
        try:
            return self.eval(body, frame)
        finally:
            self.depth -= 1

    def frame(
        self, name: str, params: c.Params, env: Env, args: list[Any], span: Span | None
    ) -> Env:
        """The frame of a call: parameters bound to the arguments (defaults evaluated)."""
        if not params.accepts(len(args)):
            raise CplError(f"{name} expects {params.describe()} arguments, got {len(args)}", span)
        frame = Env(env)
        for pname, value in zip(params.required, args, strict=False):
            frame.vars[pname] = value
        rest = list(args[len(params.required) :])
        for pname, default in params.optional:
            frame.vars[pname] = rest.pop(0) if rest else self.eval(default, frame)
        if params.rest is not None:
            frame.vars[params.rest] = lisp_list(rest)
        return frame

    # ------------------------------------------------------------ plans
    def _designator(self, e: c.Designator, env: Env) -> DesignatorValue:
        return DesignatorValue(e.kind, tuple((k, self.eval(v, env)) for k, v in e.props))

    def _perform(self, e: c.Perform, env: Env) -> Any:
        desig = self.eval(e.designator, env)
        if not isinstance(desig, DesignatorValue):
            raise CplError(f"PERFORM of a non-designator {lisp_text(desig)}", e.span)
        plain = desig.to_plain()
        self.trace.performs.append(Performed(plain, self.clock))
        self.clock += 1
        return from_plain(self.world.perform(plain))

    def _perform_watched(self, e: c.Perform, env: Env) -> Any:
        if self._monitors:
            self._fire(e.span)
        return self._perform(e, env)

    def _monitored(self, e: c.Monitored, env: Env) -> Any:
        """Run the body with its monitors watching (see `c.Monitored`)."""
        watch = _Watch(e, tuple(self.eval(m.fluent, env) for m in e.monitors), env)
        self._monitors.append(watch)
        try:
            self._fire(e.span)
            value = self.eval(e.body, env)
            self._fire(e.span)
            return value
        except _Ended as ended:
            if ended.watch is not watch:
                raise
            return True  # the value of the wait-for that ended it
        finally:
            self._monitors.remove(watch)

    def _fire(self, span: Span | None) -> None:
        """At a point of the watched code: each monitor's fluent is read; a whenever's
        body runs while it is true (read again after each run), a true wait-for ends
        its watched code."""
        watches, self._monitors = self._monitors, []
        try:
            for watch in watches:
                for monitor, fluent in zip(watch.node.monitors, watch.fluents, strict=True):
                    while self._truthy(self.apply("VALUE", [fluent], span), monitor.span):
                        if monitor.body is None:
                            raise _Ended(watch)
                        self.eval(monitor.body, watch.env)
        finally:
            self._monitors = watches

    def _pursue(self, e: c.Pursue, env: Env) -> Any:
        """The first child runs (it finishes first when run sequentially); with
        several, what the others do is not explored: the world is told, so no
        verdict of Safe rests on it."""
        if len(e.children) > 1:
            note = getattr(self.world, "assumed", None)
            if note is not None:
                note(
                    f"{e.span}: a pursue of {len(e.children)} children ran its first only;"
                    " what the others do is not explored"
                )
        return self.eval(e.children[0], env) if e.children else None

    def _par(self, e: c.Par, env: Env) -> Any:
        start = end = self.clock
        try:
            for child in e.children:
                self.clock = start
                self.eval(child, env)
                end = max(end, self.clock)
        finally:
            self.clock = max(end, self.clock)
        return None

    def _try_in_order(self, e: c.TryInOrder, env: Env) -> Any:
        failures: list[Failure] = []
        for child in e.children:
            try:
                return self.eval(child, env)
            except CplFailure as f:
                failures.append(f.failure)
        raise CplFailure(
            Failure("COMPOSITE-FAILURE", "all alternatives failed", (), tuple(failures))
        )

    def _wfh(self, e: c.WithFailureHandling, env: Env) -> Any:
        token = object()
        while True:
            try:
                return self.eval(e.body, env)
            except CplFailure as f:
                try:
                    self._handle(e, f, token, env)
                except _Retry as r:
                    if r.token is token:
                        continue
                    raise
                raise

    def _handle(self, e: c.WithFailureHandling, f: CplFailure, token: object, env: Env) -> None:
        """Run each matching clause in order; returning normally declines."""
        for clause in e.clauses:
            if condition_isa(f.failure.type, clause.condition):
                frame = Env(env)
                frame.vars[_RETRY_KEY] = token
                if clause.var is not None:
                    frame.vars[clause.var] = f.failure
                self.eval(clause.body, frame)

    def _retry(self, e: c.Retry, env: Env) -> Any:
        frame = env.find(_RETRY_KEY)
        if frame is None:
            raise CplError("RETRY outside a failure handler", e.span)
        raise _Retry(frame.vars[_RETRY_KEY])

    def _fail(self, e: c.Fail, env: Env) -> Any:
        cond = self.concrete(self.eval(e.condition, env), e.span)
        args = tuple(self.eval(a, env) for a in e.args)
        if isinstance(cond, Failure):
            raise CplFailure(cond)
        if cond is None:
            raise CplFailure(Failure("SIMPLE-PLAN-FAILURE", "Plan failure.", args))
        if isinstance(cond, str):
            raise CplFailure(Failure("SIMPLE-PLAN-FAILURE", format_text(cond, args), args))
        if isinstance(cond, Symbol | Keyword):
            raise CplFailure(Failure(cond.name, "", args))
        raise CplError(f"FAIL with {lisp_text(cond)}", e.span)

    def _print(self, e: c.Print, env: Env) -> Any:
        args = [self.eval(a, env) for a in e.args]
        if e.op == "print":
            self.trace.prints.append(lisp_text(args[0]))
            return args[0]
        text = format_text(args[0], args[1:])
        if e.to_string:
            return text
        self.trace.prints.append(text)
        return None


_RETRY_KEY = "retry handler"
POLL_STEPS = 256  # evaluation steps between two calls of `Interpreter.poll`


def _block_key(name: str | None) -> str:
    return f"block {name or 'NIL'}"


def format_text(control: str, args: Sequence[Any]) -> str:
    """A small `format`: ~a ~s ~d ~f ~% ~& ~~."""
    out: list[str] = []
    rest = list(args)
    i = 0
    while i < len(control):
        ch = control[i]
        if ch != "~" or i + 1 >= len(control):
            out.append(ch)
            i += 1
            continue
        directive = control[i + 1].lower()
        i += 2
        if directive in "%&":
            out.append("\n")
        elif directive == "~":
            out.append("~")
        elif directive in "asdf":
            value = rest.pop(0) if rest else None
            out.append(lisp_text(value, escape=directive == "s"))
        else:
            out.append("~" + directive)
    return "".join(out)
