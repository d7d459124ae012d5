"""The binding's `[externals]` table: what an external stands for instead of "anything".

```toml
[externals]
"btr:simulate" = "nil"                          # a fixed value (Lisp syntax, or a TOML value)
"cram-tf:robot-current-pose" = { dec = "RobotPose", scale = 0.01 }   # a DEC function
"pp-plans::park-arms" = { event = "ParkingArms" }                    # a perform of this event
```

A key names an external as the plan writes it (`pkg:name`, `pkg::name` or the bare name,
any case).  A fixed value is returned on every call (arguments evaluated and ignored); a
DEC function reads its table like `[functions]` does (arguments mapped to its sorts); an
event is performed at the call (the call's arguments are the event's arguments, in order),
and the call returns what the perform returns.  A key the plan does not call is an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from seecer.cpl.load import External
from seecer.errors import SeecerError


@dataclass(frozen=True)
class ExternalSpec:
    """One override: exactly one of `value` (with `has_value`), `dec` or `event`."""

    key: str
    has_value: bool = False
    value: Any = None
    dec: str | None = None
    scale: Fraction = Fraction(1)
    event: str | None = None


def parse_specs(table: Any, where: str) -> dict[str, ExternalSpec]:
    """The `[externals]` table of a binding file, checked; keys upper-cased."""
    if not isinstance(table, dict):
        raise SeecerError(f"{where}: [externals] must be a table")
    out: dict[str, ExternalSpec] = {}
    for key, spec in table.items():
        name = str(key).upper()
        if isinstance(spec, dict):
            known = {"dec", "scale", "event", "value"}
            extra = set(spec) - known
            if extra or len(set(spec) & {"dec", "event", "value"}) != 1:
                raise SeecerError(
                    f"{where}: [externals] {key!r} needs exactly one of value, dec or event"
                )
            if "value" in spec:
                out[name] = ExternalSpec(key, True, _value(spec["value"], key, where))
            elif "dec" in spec:
                scale = spec.get("scale", 1)
                if isinstance(scale, bool) or not isinstance(scale, int | float):
                    raise SeecerError(f"{where}: [externals] {key!r}: scale must be a number")
                out[name] = ExternalSpec(key, dec=str(spec["dec"]), scale=Fraction(str(scale)))
            else:
                out[name] = ExternalSpec(key, event=str(spec["event"]))
        else:
            out[name] = ExternalSpec(key, True, _value(spec, key, where))
    return out


def _value(raw: Any, key: str, where: str) -> Any:
    """A plan value from a TOML value: strings are read as Lisp data."""
    from seecer.cpl.errors import CplError
    from seecer.cpl.lowering import datum
    from seecer.cpl.reader import read_text

    if isinstance(raw, bool):
        return True if raw else None
    if isinstance(raw, int):
        return raw
    if isinstance(raw, float):
        if raw != raw or raw in (float("inf"), float("-inf")):
            raise SeecerError(f"{where}: [externals] {key!r}: not a finite number")
        return Fraction(repr(raw))
    if isinstance(raw, str):
        try:
            forms = read_text(raw, f"{where} [externals] {key}")
        except CplError as exc:
            raise SeecerError(f"{where}: [externals] {key!r}: {exc.message}") from None
        if len(forms) != 1:
            raise SeecerError(f"{where}: [externals] {key!r}: give one Lisp value")
        return datum(forms[0])
    raise SeecerError(f"{where}: [externals] {key!r}: give a string, number or table")


def match(specs: dict[str, ExternalSpec], externals: list[External], where: str) -> dict:
    """The specs by the canonical name of the external each names."""
    out: dict[str, ExternalSpec] = {}
    for key, spec in specs.items():
        found = [
            x
            for x in externals
            if key in (x.name, x.shown.upper(), x.shown.upper().replace(":", "::", 1))
            or key.replace("::", ":") == x.shown.upper()
        ]
        if not found:
            raise SeecerError(f"{where}: [externals] {spec.key!r}: the plan calls no such external")
        out[found[0].name] = spec
    return out
