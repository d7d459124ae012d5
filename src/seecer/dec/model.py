"""Decoded models and their listing in the DEC reasoner's output format."""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from seecer.dec.ir import format_atom, format_value


@dataclass
class DecModel:
    """Truth values of the ground atoms of one model (SAT variables and fixed atoms)."""

    values: dict[tuple, bool]
    tmin: int
    tmax: int

    def holds(self, fluent: tuple, t: int) -> bool | None:
        return self.values.get(("HoldsAt", (fluent, t)))

    def true_fluents(self, t: int) -> list[tuple]:
        return sorted(
            (k[1][0] for k, v in self.values.items() if v and k[0] == "HoldsAt" and k[1][1] == t),
            key=format_value,
        )

    def happens(self, t: int) -> list[tuple]:
        return sorted(
            (k[1][0] for k, v in self.values.items() if v and k[0] == "Happens" and k[1][1] == t),
            key=format_value,
        )

    def others(self) -> list[tuple[tuple, bool]]:
        """Atoms shown in the P section: everything but HoldsAt and true Happens."""
        return [
            (k, v)
            for k, v in self.values.items()
            if k[0] != "HoldsAt" and not (k[0] == "Happens" and v)
        ]


def _time_index(key: tuple, tmin: int, tmax: int) -> int | None:
    """The timepoint an atom is listed under when timediff is off.

    Like the DEC reasoner: an atom whose last argument is an integer within the
    time range goes under that timepoint (whatever the argument's sort).
    """
    args = key[1]
    if not args:
        return None
    t = args[-1]
    if isinstance(t, int) and not isinstance(t, bool) and tmin <= t <= tmax:
        return t
    return None


def listing_lines(
    model: DecModel,
    timediff: bool = True,
    showpred: bool = True,
) -> list[str]:
    """The lines of one model as the DEC reasoner prints them (after `model k:`)."""
    lines: list[str] = []
    tmin, tmax = model.tmin, model.tmax
    if timediff:
        prev: set[tuple] = set()
        for t in range(tmin, tmax + 1):
            lines.append(str(t))
            now = set(model.true_fluents(t))
            if t == tmin:
                lines.extend(f"{format_value(f)}." for f in sorted(now, key=format_value))
            else:
                lines.extend(f"-{format_value(f)}." for f in sorted(prev - now, key=format_value))
                lines.extend(f"+{format_value(f)}." for f in sorted(now - prev, key=format_value))
            lines.extend(f"Happens({format_value(e)}, {t})." for e in model.happens(t))
            prev = now
        if showpred:
            lines.append("P")
            rest = model.others()
            pos = sorted(format_atom(k[0], k[1]) for k, v in rest if v)
            negs = sorted(format_atom(k[0], k[1]) for k, v in rest if not v)
            lines.extend(f"{a}." for a in pos)
            lines.extend(f"!{a}." for a in negs)
        return lines
    per_time: dict[int, list[str]] = {t: [] for t in range(tmin, tmax + 1)}
    happened: dict[int, list[str]] = {t: [] for t in range(tmin, tmax + 1)}
    untimed: list[str] = []
    for k, v in model.values.items():
        text = ("" if v else "!") + format_atom(k[0], k[1]) + "."
        t = _time_index(k, tmin, tmax)
        if t is None:
            untimed.append(text)
        elif v and k[0] == "Happens":
            happened[t].append(text)
        else:
            per_time[t].append(text)
    for t in range(tmin, tmax + 1):
        lines.append(str(t))
        lines.extend(sorted(per_time[t]))
        lines.extend(sorted(happened[t]))
    if showpred:
        lines.append("P")
        lines.extend(sorted(untimed))
    return lines


def normal_diff(old: list[str], new: list[str]) -> list[str]:
    """A `diff` (normal format) of two listings, as the DEC reasoner's modeldiff shows."""
    out: list[str] = []
    sm = difflib.SequenceMatcher(a=old, b=new, autojunk=False)

    def rng(lo: int, hi: int) -> str:
        return str(lo + 1) if hi - lo == 1 else f"{lo + 1},{hi}"

    for tag, i1, i2, j1, j2 in sm.get_opcodes():
        if tag == "equal":
            continue
        if tag == "replace":
            out.append(f"{rng(i1, i2)}c{rng(j1, j2)}")
            out.extend(f"< {line}" for line in old[i1:i2])
            out.append("---")
            out.extend(f"> {line}" for line in new[j1:j2])
        elif tag == "delete":
            out.append(f"{rng(i1, i2)}d{j1}")
            out.extend(f"< {line}" for line in old[i1:i2])
        else:
            out.append(f"{i1}a{rng(j1, j2)}")
            out.extend(f"> {line}" for line in new[j1:j2])
    return out
