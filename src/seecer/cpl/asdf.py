"""ASDF systems: the source files of a `defsystem`, in the order ASDF loads them.

A `.asd` file is read (never evaluated) with the plan reader.  Its `defsystem` (the one
named like the file, else the first) lists `:components`: `(:file "name")` is
`name.lisp`, `(:module "dir" :components (...))` a subdirectory (`:pathname` may rename
it).  Within one list of components, `:serial t` loads them in the order written, and a
component's `:depends-on ("other" ...)` loads the named siblings first; otherwise the
order written is kept.  Dependencies on other systems (`:depends-on` of the system
itself) are not read: what they define is external.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from seecer.cpl.errors import CplError
from seecer.cpl.forms import Form, Keyword, SList, String, Symbol, head_name, show
from seecer.cpl.reader import read_file


def source_files(paths: Sequence[str | Path]) -> list[Path]:
    """The files to read for `paths`: a `.lisp` as it is, a `.asd` as its components."""
    out: list[Path] = []
    for path in paths:
        p = Path(path)
        files = system_files(p) if p.suffix.lower() == ".asd" else [p]
        for f in files:
            if f not in out:
                out.append(f)
    if not out:
        raise CplError("no plan files to read")
    return out


def system_files(asd: Path) -> list[Path]:
    """The `.lisp` files of the system defined in `asd`, in load order."""
    forms = read_file(asd)
    systems = [f for f in forms if head_name(f) == "DEFSYSTEM" and isinstance(f, SList)]
    if not systems:
        raise CplError(f"{asd}: no DEFSYSTEM in the file")
    chosen = next((s for s in systems if _name(s.items[1:2]) == asd.stem.upper()), systems[0])
    assert isinstance(chosen, SList)
    options = _plist(chosen.items[2:], chosen)
    root = asd.parent
    if "PATHNAME" in options and isinstance(options["PATHNAME"], String):
        root = root / options["PATHNAME"].value
    files = _components(options, root, chosen)
    for f in files:
        if not f.exists():
            raise CplError(f"the component file {f} does not exist", chosen.span)
    return files


def _name(items: Sequence[Form]) -> str:
    if not items:
        return ""
    item = items[0]
    if isinstance(item, Symbol | Keyword):
        return item.name
    if isinstance(item, String):
        return item.value.upper()
    return ""


def _plist(items: Sequence[Form], where: Form) -> dict[str, Form]:
    """Keyword options `:key value ...` as a dict (later duplicates ignored, as ASDF)."""
    out: dict[str, Form] = {}
    if len(items) % 2:
        raise CplError(f"odd number of options in {show(where)}", where.span)
    for key, value in zip(items[::2], items[1::2], strict=True):
        if not isinstance(key, Keyword):
            raise CplError(f"expected a keyword option, got {show(key)}", key.span)
        out.setdefault(key.name, value)
    return out


def _components(options: dict[str, Form], root: Path, where: Form) -> list[Path]:
    comps = options.get("COMPONENTS")
    if comps is None or (isinstance(comps, Symbol) and comps.name == "NIL"):
        return []
    if not isinstance(comps, SList):
        raise CplError(":components must be a list", comps.span)
    serial = isinstance(options.get("SERIAL"), Symbol) and options["SERIAL"].name == "T"  # type: ignore[union-attr]
    entries: list[tuple[str, list[str], list[Path]]] = []
    for comp in comps.items:
        if not isinstance(comp, SList) or len(comp.items) < 2:
            raise CplError(f"malformed component {show(comp)}", comp.span)
        kind = comp.items[0]
        name = comp.items[1]
        if not isinstance(kind, Keyword) or not isinstance(name, String | Symbol | Keyword):
            raise CplError(f"malformed component {show(comp)}", comp.span)
        text = name.value if isinstance(name, String) else name.name.lower()
        sub = _plist(comp.items[2:], comp)
        deps = sub.get("DEPENDS-ON")
        dep_names = []
        if isinstance(deps, SList):
            dep_names = [_name([d]) for d in deps.items]
        if kind.name == "FILE":
            given = sub.get("PATHNAME")
            rel = given.value if isinstance(given, String) else text
            path = root / rel
            if path.suffix != ".lisp":
                path = path.with_name(path.name + ".lisp")
            files = [path]
        elif kind.name == "MODULE":
            given = sub.get("PATHNAME")
            sub_root = root / (given.value if isinstance(given, String) else text)
            files = _components(sub, sub_root, comp)
        elif kind.name in ("STATIC-FILE", "DOC-FILE", "HTML-FILE"):
            continue
        else:
            raise CplError(f"unsupported component type :{kind.name.lower()}", kind.span)
        entries.append((text.upper(), dep_names, files))
    return [f for _, _, files in _order(entries, serial, where) for f in files]


def _order(
    entries: list[tuple[str, list[str], list[Path]]], serial: bool, where: Form
) -> list[tuple[str, list[str], list[Path]]]:
    """The entries in load order: serial as written, else dependencies first (stable)."""
    if serial:
        return entries
    by_name = {name: e for e in entries for name in [e[0]]}
    done: list[tuple[str, list[str], list[Path]]] = []
    state: dict[str, int] = {}  # 1 visiting, 2 done

    def visit(entry: tuple[str, list[str], list[Path]]) -> None:
        name = entry[0]
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            raise CplError(f"circular :depends-on involving {name.lower()}", where.span)
        state[name] = 1
        for dep in entry[1]:
            if dep in by_name:
                visit(by_name[dep])
        state[name] = 2
        done.append(entry)

    for entry in entries:
        visit(entry)
    return done
