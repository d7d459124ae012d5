"""Write the scaling sweep's instances from the base plans and scenarios.

    python examples/supermarket/scaling/make.py          # (re)write every instance
    python examples/supermarket/scaling/make.py --check  # exit 1 if a file differs

The Shopping Demo with N = 2..10 articles and Shelf Filling with N = 3..6
objects are the base files one directory up (shopping_demo.lisp, shopping.e,
shelf_filling.lisp, shelf_filling.e, binding.toml) with more objects: each
instance is derived by exact text replacements, so a change of a base file
reaches every instance, and a base file that no longer has the text replaced
is an error instead of a silently wrong instance. Generated files are not to
be edited by hand (tests/test_scaling_instances.py runs `--check`).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from pathlib import Path

HERE = Path(__file__).resolve().parent
BASE = HERE.parent

# Article / object names in order: the plan's keywords (:dove) and the DEC
# constants of sort object (Dove).
NAMES = [
    "dove",
    "heitmann",
    "denkmit",
    "milk",
    "cereal",
    "juice",
    "coffee",
    "tea",
    "honey",
    "soap",
]
SHOPPING = range(2, 11)
SHELF_FILLING = range(3, 7)
# Shelf Filling: the rows assigned in turn, so each row gets one object in three.
ROWS = ["top", "middle", "bottom"]
# The base scenario's table sections (supermarket.e); more are declared per instance.
BASE_TABLES = 4
TABLE_Y0, TABLE_DY, TABLE_Z = 0.2, 0.15, 0.75  # where collect-articles places (metres)
TABLE_X = -3.1

SHELF_EXPECTED = {
    3: ["Expected: Safe."],
    4: ["Expected: Safe."],
    5: [
        "Expected: UNSAFE (AllInAssignedRow): with two rows",
        "assigned twice the plan can deadlock, e.g. Dove MiddleLeft, Heitmann TableD,",
        "Denkmit TableC, Milk (Top) MiddleFarLeft, Cereal (Middle) TopFarLeft: Milk waits",
        "for the top row's left half (Dove, Cereal) and Cereal for the middle row's (Heitmann,",
        "Milk); a Safe plan would need to park one of them on the table.  Checked concretely:",
        "3 and 4 objects succeed from every initial placement (3360 and 43680 of them).",
    ],
    6: [
        "Expected: UNSAFE (AllInAssignedRow): the deadlock",
        "of 5 objects, with Denkmit and Juice (Bottom) in their row: Dove MiddleLeft,",
        "Heitmann TableD, Denkmit BottomFarRight, Milk (Top) MiddleFarLeft, Cereal (Middle)",
        "TopFarLeft, Juice BottomRight.  Dove goes to TopLeft, Heitmann to MiddleLeft; then",
        "Milk waits for the top row's left half (Dove, Cereal) and Cereal for the middle",
        "row's (Heitmann, Milk), whatever *max-rounds*.  Checked concretely from that state",
        "(tests/test_scaling_instances.py): Milk and Cereal end out of their rows.",
    ],
}


def constant(name: str) -> str:
    """The DEC constant of a plan keyword's name: `dove` -> `Dove`."""
    return name.capitalize()


def table_section(k: int) -> str:
    """The k-th table section (0-based): TableA, TableB, ..."""
    return "Table" + chr(ord("A") + k)


def table_y(k: int) -> float:
    """Where collect-articles puts the k-th article, in metres."""
    return round(TABLE_Y0 + TABLE_DY * k, 2)


def replace_once(text: str, old: str, new: str, what: str) -> str:
    """`text` with the one occurrence of `old` replaced; an error if it is not there once."""
    if text.count(old) != 1:
        raise SystemExit(f"make.py: {what}: expected {old!r} exactly once")
    return text.replace(old, new)


def block_from(text: str, start: str, what: str) -> str:
    """The tail of `text` from the line beginning with `start`."""
    lines = text.splitlines(keepends=True)
    for i, line in enumerate(lines):
        if line.startswith(start):
            return "".join(lines[i:])
    raise SystemExit(f"make.py: {what}: no line beginning {start!r}")


def line_starting(text: str, start: str, what: str) -> str:
    """The one line of `text` that begins with `start` (with its newline)."""
    found = [line for line in text.splitlines(keepends=True) if line.startswith(start)]
    if len(found) != 1:
        raise SystemExit(f"make.py: {what}: expected one line beginning {start!r}")
    return found[0]


def keywords(names: list[str]) -> str:
    return " ".join(f":{n}" for n in names)


def shopping_plan(n: int) -> str:
    what = "shopping_demo.lisp"
    text = (BASE / what).read_text()
    text = replace_once(
        text,
        ";;; The CRAM Shopping Demo (after cram_pr2_shopping_demo, 2019), for seecer.\n",
        f";;; The CRAM Shopping Demo with {n} articles (generated from ../shopping_demo.lisp).\n",
        what,
    )
    text = replace_once(
        text,
        "seecer verify shopping_demo.lisp --env shopping.e ",
        f"seecer verify shopping_demo_{n}.lisp --env shopping_{n}.e ",
        what,
    )
    return replace_once(
        text,
        f"(defparameter *articles* '({keywords(NAMES[:2])}))",
        f"(defparameter *articles* '({keywords(NAMES[:n])}))",
        what,
    )


def shopping_scenario(n: int) -> str:
    what = "shopping.e"
    text = (BASE / what).read_text()
    out = [
        f"; Shopping Demo scaling point: {n} articles on the shelf (see ../shopping.e).\n",
        f"; Plan: shopping_demo_{n}.lisp; binding: binding.toml (this directory).\n",
        "\n",
        "load ../supermarket.e\n",
        "\n",
        "object " + ", ".join(constant(a) for a in NAMES[:n]) + "\n",
        "\n",
    ]
    extra = range(BASE_TABLES, n)
    if extra:
        out.append("; more table sections for more articles\n")
        out.append("tablesection " + ", ".join(table_section(k) for k in extra) + "\n")
        for k in extra:
            cm_y, cm_z = round(100 * table_y(k)), round(100 * TABLE_Z)
            out.append(f"Y({table_section(k)})={cm_y}. Z({table_section(k)})={cm_z}.\n")
        out.append("\n")
    out.append(line_starting(text, "[object,place] ", what))
    out.append(line_starting(text, "[object,row] ", what))
    out.append("\n")
    out.append(block_from(text, "; Goal of the Shopping Demo", what))
    return "".join(out)


def assigned_rows(n: int) -> list[tuple[str, str]]:
    return [(name, ROWS[i % len(ROWS)]) for i, name in enumerate(NAMES[:n])]


def shelf_plan(n: int) -> str:
    what = "shelf_filling.lisp"
    text = (BASE / what).read_text()
    text = replace_once(
        text,
        ";;; Shelf Filling, for seecer: put every object into its assigned shelf row.\n",
        f";;; Shelf Filling with {n} objects (generated from ../shelf_filling.lisp).\n",
        what,
    )
    text = replace_once(
        text,
        "seecer verify shelf_filling.lisp --env shelf_filling.e ",
        f"seecer verify shelf_filling_{n}.lisp --env shelf_filling_{n}.e ",
        what,
    )
    expected = ";;; Entry: MAIN, no arguments.  " + "\n;;; ".join(SHELF_EXPECTED[n]) + "\n"
    text = replace_once(text, ";;; Entry: MAIN, no arguments.  Expected: Safe.\n", expected, what)
    base_rows = " ".join(f"(:{o} :{r})" for o, r in assigned_rows(3))
    rows = "\n    ".join(f"(:{o} :{r})" for o, r in assigned_rows(n))
    return replace_once(
        text,
        f"(defparameter *objects* '({keywords(NAMES[:3])}))\n"
        f"(defparameter *assigned-rows* '({base_rows}))\n",
        f"(defparameter *objects* '({keywords(NAMES[:n])}))\n"
        f"(defparameter *assigned-rows*\n  '({rows}))\n",
        what,
    )


def shelf_scenario(n: int) -> str:
    what = "shelf_filling.e"
    text = (BASE / what).read_text()
    out = [
        f"; Shelf Filling scaling point: {n} objects anywhere (see ../shelf_filling.e).\n",
        f"; Plan: shelf_filling_{n}.lisp; binding: binding.toml (this directory).\n",
        "\n",
        "load ../supermarket.e\n",
        "\n",
        "object " + ", ".join(constant(o) for o in NAMES[:n]) + "\n",
        "\n",
    ]
    out += [f"AssignedRow({constant(o)},{constant(r)}).\n" for o, r in assigned_rows(n)]
    out.append(line_starting(text, "completion AssignedRow", what))
    out.append("\n")
    out.append(block_from(text, "; Goal of Shelf Filling", what))
    return "".join(out)


def binding() -> str:
    """../binding.toml plus the poses of the table sections the instances add."""
    what = "binding.toml"
    text = (BASE / what).read_text()
    first, last = table_section(BASE_TABLES), table_section(max(SHOPPING) - 1)
    text = replace_once(
        text,
        "# How the supermarket plans (*.lisp here) meet supermarket.e; see docs/binding.md.\n",
        f"# The binding of ../binding.toml (written by make.py) plus the table sections\n"
        f"# {first}..{last} of the larger shopping_N.e (the others do not declare them).\n",
        what,
    )
    last_base = table_section(BASE_TABLES - 1)
    line = line_starting(text, f"{last_base} = ", what)
    if not text.endswith(line):
        raise SystemExit(f"make.py: {what}: expected the {last_base} pose last")
    return text + "".join(
        f"{table_section(k)} = [{TABLE_X}, {table_y(k)}, {TABLE_Z}]\n"
        for k in range(BASE_TABLES, max(SHOPPING))
    )


def instances() -> Iterator[tuple[str, str]]:
    """Every generated file: (name in this directory, contents)."""
    for n in SHOPPING:
        yield f"shopping_demo_{n}.lisp", shopping_plan(n)
        yield f"shopping_{n}.e", shopping_scenario(n)
    for n in SHELF_FILLING:
        yield f"shelf_filling_{n}.lisp", shelf_plan(n)
        yield f"shelf_filling_{n}.e", shelf_scenario(n)
    yield "binding.toml", binding()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file differs")
    args = ap.parse_args(argv)
    stale = []
    for name, text in instances():
        path = HERE / name
        current = path.read_text() if path.exists() else None
        if current == text:
            continue
        if args.check:
            stale.append(name)
            state = "is missing" if current is None else "differs from what make.py writes"
            print(f"make.py --check: {path} {state}", file=sys.stderr)
        else:
            path.write_text(text)
            print(f"wrote {path}")
    if stale:
        print("run: python examples/supermarket/scaling/make.py", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
