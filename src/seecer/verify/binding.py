"""How plan values and designators map to DEC symbols (see docs/binding.md).

Conventions first (designator type `picking-up` -> event `PickingUp`, keyword
`:left` -> constant `Left`, an event parameter of sort s takes the designator
property named s); a TOML binding file overrides them where they do not fit.
"""

from __future__ import annotations

import math
import re
import sys
import tomllib
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from seecer.cpl.forms import Keyword
from seecer.cpl.natives import shown as lisp_shown
from seecer.cpl.values import Pose, Vec3
from seecer.dec import ir
from seecer.dec.domain import Domain
from seecer.dec.syntax import Span
from seecer.errors import SeecerError
from seecer.source import read_source


def camel(name: str) -> str:
    """`picking-up` / `:PICKING-UP` / `picking_up` -> `PickingUp`."""
    name = name.lstrip(":").lstrip("'")
    parts = [p for p in re.split(r"[-_\s]+", name) if p]
    return "".join(p[:1].upper() + p[1:].lower() for p in parts)


def kebab(name: str) -> str:
    """`DetectionPose` -> `DETECTION-POSE` (the keyword a constant comes from)."""
    out = re.sub(r"(?<=[a-z0-9])([A-Z])", r"-\1", name)
    out = re.sub(r"(?<=[A-Z])([A-Z][a-z])", r"-\1", out)
    return out.upper()


def _norm_key(name: str) -> str:
    return name.lower().replace("-", "").replace("_", "")


@dataclass
class FunctionBinding:
    dec: str
    scale: Fraction = Fraction(1)


@dataclass
class Binding:
    """Overrides from a TOML file; empty means conventions only."""

    events: dict[str, list[str]] = field(default_factory=dict)
    event_names: dict[str, str] = field(default_factory=dict)
    poses: list[tuple[str, tuple[Fraction, Fraction, Fraction]]] = field(default_factory=list)
    functions: dict[str, FunctionBinding] = field(default_factory=dict)
    constants: dict[str, str] = field(default_factory=dict)
    # Designator properties an event deliberately does not model (no lint warning).
    ignored: dict[str, list[str]] = field(default_factory=dict)
    externals: dict[str, Any] = field(default_factory=dict)  # see seecer.verify.externals
    path: str | None = None

    @classmethod
    def load(cls, path: str | None) -> Binding:
        """The binding in the TOML file `path` (None: conventions only).

        The whole schema is checked here, so a wrong value is a located error
        (`file:line:col`, or the file and key path where the line is not found)
        and never a crash later: see `_Schema`.
        """
        if path is None:
            return cls()
        text = read_source(path, "the binding file")
        return _Schema(path, text).binding(_parse_toml(path, text))


_SECTIONS = ("events", "poses", "functions", "constants", "externals")
_TOML_POSITION = re.compile(r"^(.*) \(at line (\d+), column (\d+)\)$")
_TOML_NESTING_FRAMES = 400
"""Python frames the TOML parser may use: arrays or inline tables nested about 100
deep (a binding needs 2); deeper nesting is an error instead of a RecursionError."""


def _parse_toml(path: str, text: str) -> dict[str, Any]:
    """`text` parsed as TOML; a syntax error or absurd nesting is a located error."""
    depth = _frame_depth()
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(depth + _TOML_NESTING_FRAMES)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        m = _TOML_POSITION.match(message)
        if m is not None:
            raise SeecerError(m.group(1), Span(path, int(m.group(2)), int(m.group(3)))) from None
        if message.endswith(" (at end of document)"):  # after the last character
            lines = text.split("\n")
            end = Span(path, len(lines), len(lines[-1]) + 1)
            raise SeecerError(message.removesuffix(" (at end of document)"), end) from None
        raise SeecerError(f"{path}: {message}") from None
    except RecursionError:
        raise SeecerError(f"{path}: arrays or tables nested too deeply") from None
    finally:
        sys.setrecursionlimit(old)


def _frame_depth() -> int:
    depth, frame = 0, sys._getframe()
    while frame is not None:
        depth, frame = depth + 1, frame.f_back
    return depth


class _Schema:
    """Checks a parsed binding against the schema of docs/binding.md and builds it.

    ```
    [events.NAME]   args = [STRING, ...]   designator = STRING
    [poses]         NAME = [NUMBER, NUMBER, NUMBER]      (finite numbers)
    [functions]     NAME = STRING  or  [functions.NAME] dec = STRING, scale = NUMBER
    [constants]     NAME = STRING
    ```

    Unknown sections and keys are errors too (a misspelt `arg` would otherwise be
    ignored silently).
    """

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.lines = text.splitlines()

    def binding(self, data: dict[str, Any]) -> Binding:
        b = Binding(path=self.path)
        self._known(data, (), _SECTIONS)
        for name, spec in self._table(data, ("events",)).items():
            where = ("events", name)
            spec = self._table(data["events"], where)
            self._known(spec, where, ("args", "designator", "ignore"))
            if "args" in spec:
                b.events[name] = self._strings(spec["args"], (*where, "args"))
            if "designator" in spec:
                designator = self._string(spec["designator"], (*where, "designator"))
                b.event_names[_norm_key(designator)] = name
            if "ignore" in spec:
                b.ignored[name] = self._strings(spec["ignore"], (*where, "ignore"))
        for name, coords in self._table(data, ("poses",)).items():
            b.poses.append((name, self._pose(coords, ("poses", name))))
        for name, spec in self._table(data, ("functions",)).items():
            where = ("functions", name)
            if isinstance(spec, str):
                b.functions[name.upper()] = FunctionBinding(spec)
                continue
            spec = self._table(data["functions"], where, "a DEC function name or a table")
            self._known(spec, where, ("dec", "scale"))
            if "dec" not in spec:
                raise self._error(where, 'needs `dec = "F"`, the DEC function it reads')
            dec = self._string(spec["dec"], (*where, "dec"))
            scale = self._number(spec.get("scale", 1), (*where, "scale"))
            b.functions[name.upper()] = FunctionBinding(dec, scale)
        for plan_name, const in self._table(data, ("constants",)).items():
            value = self._string(const, ("constants", plan_name))
            b.constants[plan_name.upper().lstrip(":")] = value
        if "externals" in data:
            from seecer.verify.externals import parse_specs

            b.externals = parse_specs(self._table(data, ("externals",)), self.path)
        return b

    # ------------------------------------------------------------ value checks

    def _table(
        self, data: dict[str, Any], where: tuple[str, ...], what: str = "a table"
    ) -> dict[str, Any]:
        value = data.get(where[-1], {})
        if not isinstance(value, dict):
            raise self._error(where, f"must be {what}, not {_kind(value)}")
        return value

    def _known(self, table: dict[str, Any], where: tuple[str, ...], keys: tuple[str, ...]) -> None:
        for key in table:
            if key not in keys:
                inside = f"[{'.'.join(where)}]" if where else "a binding"
                raise self._error(
                    (*where, key), f"unknown key in {inside} (known: {', '.join(keys)})"
                )

    def _string(self, value: Any, where: tuple[str, ...]) -> str:
        if not isinstance(value, str) or not value.strip():
            raise self._error(where, f"must be a non-empty string, not {_kind(value)}")
        return value

    def _strings(self, value: Any, where: tuple[str, ...]) -> list[str]:
        if not isinstance(value, list):
            raise self._error(where, f"must be a list of strings, not {_kind(value)}")
        return [self._string(v, where) for v in value]

    def _number(self, value: Any, where: tuple[str, ...]) -> Fraction:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self._error(where, f"must be a number, not {_kind(value)}")
        if not math.isfinite(value):
            raise self._error(where, f"must be a finite number, not {value}")
        return Fraction(str(value))

    def _pose(self, value: Any, where: tuple[str, ...]) -> tuple[Fraction, Fraction, Fraction]:
        if not (isinstance(value, list) and len(value) == 3):
            raise self._error(where, f"a pose must be [x, y, z], not {_kind(value)}")
        x, y, z = (self._number(c, where) for c in value)
        return x, y, z

    # ------------------------------------------------------------ positions

    def _error(self, where: tuple[str, ...], message: str) -> SeecerError:
        shown = ".".join(where)
        span = self._locate(where)
        if span is None:
            return SeecerError(f"{self.path}: {shown}: {message}")
        return SeecerError(f"{shown}: {message}", span)

    def _locate(self, where: tuple[str, ...]) -> Span | None:
        """Where the key path `where` is written: its `key =` line (the value's column)
        or its `[table]` header; None when the text does not show it plainly."""
        table: tuple[str, ...] = ()
        for number, line in enumerate(self.lines, 1):
            header = _TOML_HEADER.match(line)
            if header:
                table = _toml_keys(header.group(1))
                if table[: len(where)] == where:  # `[a.b]` also shows the key `a`
                    return Span(self.path, number, header.start(1) + 1)
                continue
            assign = _TOML_ASSIGN.match(line)
            if assign and (*table, *_toml_keys(assign.group(1))) == where:
                return Span(self.path, number, assign.end() + 1)
        return None


_TOML_HEADER = re.compile(r"^\s*\[\[?\s*([^\[\]]+?)\s*\]\]?\s*(?:#.*)?$")
_TOML_ASSIGN = re.compile(r"^\s*([A-Za-z0-9_\-\"'. ]+?)\s*=\s*")


def _toml_keys(dotted: str) -> tuple[str, ...]:
    """`events.Going` / `"a b".c` -> its keys (quoted keys without dots only)."""
    return tuple(part.strip().strip("\"'") for part in dotted.split("."))


def _kind(value: Any) -> str:
    """A value as the user wrote it, for messages."""
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, int | float):
        return f"the number {value}"
    return f"a {type(value).__name__}"


class Mapper:
    """Applies a binding to one domain: events for designators, constants for values."""

    def __init__(self, dom: Domain, binding: Binding) -> None:
        self.dom = dom
        self.binding = binding
        self._const_keyword = {c: kebab(c) for c in dom.constants}
        self._keyword_const = {k: c for c, k in self._const_keyword.items()}

    # ------------------------------------------------------------ values

    def to_dec(self, value: Any, sort: str, what: str) -> ir.Value:
        """The DEC value of sort `sort` a plan value stands for."""
        dom = self.dom
        if isinstance(value, dict) and "kind" in value:
            value = self._designator_value(value, what)
        if isinstance(value, str) and value.startswith(":"):
            value = Keyword(value[1:].upper())
        if isinstance(value, Keyword):
            name = (
                self.binding.constants.get(value.name)
                or self._keyword_const.get(value.name)
                or camel(value.name)
            )
            if not dom.in_sort(name, sort):
                raise SeecerError(
                    f"{what}: {value} names no constant of sort '{sort}' (looked for {name})"
                )
            return name
        if isinstance(value, bool) or value is None:
            raise SeecerError(f"{what}: {lisp_shown(value)} is not a value of sort '{sort}'")
        if isinstance(value, (int, Fraction)):
            if isinstance(value, Fraction) and value.denominator != 1:
                raise SeecerError(f"{what}: {value} is not an integer of sort '{sort}'")
            v = int(value)
            if not dom.in_sort(v, sort):
                raise SeecerError(f"{what}: {v} is not in sort '{sort}'")
            return v
        if isinstance(value, (Pose, Vec3)):
            return self._pose(value, sort, what)
        if isinstance(value, str) and dom.in_sort(value, sort):
            return value
        raise SeecerError(f"{what}: cannot map {lisp_shown(value)} to sort '{sort}'")

    def _designator_value(self, desig: dict, what: str) -> Any:
        for key in ("pose", "name", "type"):
            if key in desig:
                return desig[key]
        raise SeecerError(f"{what}: a {desig.get('kind')} designator without pose, name or type")

    def _pose(self, value: Pose | Vec3, sort: str, what: str) -> str:
        v = value.origin if isinstance(value, Pose) else value
        coords = (Fraction(v.x), Fraction(v.y), Fraction(v.z))
        tol = Fraction(1, 1_000_000)
        for name, want in self.binding.poses:
            if all(abs(a - b) <= tol for a, b in zip(coords, want, strict=True)):
                if not self.dom.in_sort(name, sort):
                    raise SeecerError(f"{what}: pose {name} is not of sort '{sort}'")
                return name
        shown = ", ".join(str(float(c)) for c in coords)
        raise SeecerError(
            f"{what}: no constant for the pose ({shown}); list it under [poses] in the binding"
        )

    def to_plan(self, value: ir.Value) -> Any:
        """The plan's view of a DEC value: a keyword for a constant, an int for an int."""
        if isinstance(value, str):
            return Keyword(self._const_keyword.get(value, kebab(value)))
        return value

    # ------------------------------------------------------------ events

    def event_for(self, desig: dict, what: str) -> tuple:
        """The ground event a performed designator stands for."""
        dtype = desig.get("type")
        if dtype is None:
            raise SeecerError(f"{what}: designator without a type")
        dname = str(dtype)
        name = self.binding.event_names.get(_norm_key(dname.lstrip(":"))) or camel(dname)
        sym = self.dom.symbols.get(name)
        if sym is None or sym.kind != "ctor" or sym.sort != "event":
            raise SeecerError(
                f"{what}: the designator type {dname} maps to no event (looked for event "
                f"'{name}'; declare it or map it in the binding under [events.NAME])"
            )
        keys = self.binding.events.get(name)
        args = []
        for i, sort in enumerate(sym.arg_sorts):
            key = keys[i] if keys and i < len(keys) else None
            value = self._prop(desig, key, sort)
            if value is _MISSING:
                raise SeecerError(
                    f"{what}: event {name} needs a '{key or sort}' property "
                    f"(argument {i + 1}, sort {sort}); map another with "
                    f"[events.{name}] args = [...] in the binding"
                )
            args.append(self.to_dec(value, sort, f"{what}, {name} argument {i + 1}"))
        return (name, *args)

    def argument_sort(self, desig: dict, prop: str) -> str | None:
        """The sort of the argument of the designator's event that property `prop` fills."""
        dname = str(desig.get("type", ""))
        name = self.binding.event_names.get(_norm_key(dname.lstrip(":"))) or camel(dname)
        sym = self.dom.symbols.get(name)
        if sym is None or sym.kind != "ctor" or sym.sort != "event":
            return None
        keys = self.binding.events.get(name)
        for i, sort in enumerate(sym.arg_sorts):
            key = keys[i] if keys and i < len(keys) else sort
            if _norm_key(key) == _norm_key(prop):
                return sort
        return None

    def _prop(self, desig: dict, key: str | None, sort: str) -> Any:
        wanted = _norm_key(key or sort)
        for k, v in desig.items():
            if k != "kind" and _norm_key(k) == wanted:
                return v
        return _MISSING

    # ------------------------------------------------------------ functions

    def function_for(self, plan_name: str) -> FunctionBinding | None:
        fb = self.binding.functions.get(plan_name.upper())
        if fb is not None:
            return fb
        name = camel(plan_name)
        sym = self.dom.symbols.get(name)
        if sym is not None and sym.kind == "function":
            return FunctionBinding(name)
        return None

    def call_function(self, fb: FunctionBinding, args: list[Any], what: str) -> Any:
        sym = self.dom.symbols.get(fb.dec)
        if sym is None or sym.kind != "function":
            raise SeecerError(f"{what}: the binding names no DEC function '{fb.dec}'")
        if len(args) != len(sym.arg_sorts):
            raise SeecerError(f"{what}: {fb.dec} takes {len(sym.arg_sorts)} arguments")
        dec_args = tuple(
            self.to_dec(a, s, f"{what}, argument {i + 1}")
            for i, (a, s) in enumerate(zip(args, sym.arg_sorts, strict=True))
        )
        table = self.dom.function_tables.get(fb.dec, {})
        if dec_args not in table:
            shown = ", ".join(ir.format_value(a) for a in dec_args)
            raise SeecerError(f"{what}: {fb.dec}({shown}) has no value in the environment")
        value = table[dec_args]
        if isinstance(value, int):
            out = Fraction(value) * fb.scale
            return int(out) if out.denominator == 1 else out
        return self.to_plan(value)


_MISSING = object()
