"""How plan values and designators map to DEC symbols (see docs/binding.md).

Conventions first (designator type `picking-up` -> event `PickingUp`, keyword
`:left` -> constant `Left`, an event parameter of sort s takes the designator
property named s); a TOML binding file overrides them where they do not fit.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from seecer.cpl.forms import Keyword
from seecer.cpl.natives import shown as lisp_shown
from seecer.cpl.values import Pose, Vec3
from seecer.dec import ir
from seecer.dec.domain import Domain
from seecer.errors import SeecerError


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
        if path is None:
            return cls()
        try:
            data = tomllib.loads(Path(path).read_text())
        except OSError as exc:
            raise SeecerError(f"cannot read binding file {path}: {exc.strerror}") from None
        except tomllib.TOMLDecodeError as exc:
            raise SeecerError(f"{path}: {exc}") from None
        b = cls(path=path)
        for name, spec in data.get("events", {}).items():
            if not isinstance(spec, dict):
                raise SeecerError(f"{path}: [events.{name}] must be a table")
            if "args" in spec:
                b.events[name] = [str(a) for a in spec["args"]]
            if "designator" in spec:
                b.event_names[_norm_key(str(spec["designator"]))] = name
            if "ignore" in spec:
                b.ignored[name] = [str(a) for a in spec["ignore"]]
        for name, coords in data.get("poses", {}).items():
            if not (isinstance(coords, list) and len(coords) == 3):
                raise SeecerError(f"{path}: pose {name} must be [x, y, z]")
            b.poses.append((name, tuple(Fraction(str(c)) for c in coords)))  # type: ignore[misc]
        for name, spec in data.get("functions", {}).items():
            if isinstance(spec, str):
                b.functions[name.upper()] = FunctionBinding(spec)
            else:
                scale = Fraction(str(spec.get("scale", 1)))
                b.functions[name.upper()] = FunctionBinding(str(spec["dec"]), scale)
        for plan_name, const in data.get("constants", {}).items():
            b.constants[plan_name.upper().lstrip(":")] = str(const)
        if "externals" in data:
            from seecer.verify.externals import parse_specs

            b.externals = parse_specs(data["externals"], path)
        return b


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
