"""Conformance against the DEC reasoner's shipped examples (shared corpus).

Used by tests/test_conformance.py and runnable directly:
`python tests/conformance.py [NAME-SUBSTRING]` prints one line per example.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "dec-reasoner"


@dataclass
class Expected:
    file: str
    count: int


def expected_examples() -> list[Expected]:
    out = []
    for line in (SHARED / "examples" / "list").read_text().splitlines():
        line = line.strip()
        if not line or line.startswith(";"):
            continue
        name, count = line.split("|")
        out.append(Expected(name, int(count)))
    return out


def reference_listing(txt: Path) -> tuple[list[str], dict[str, bool]] | None:
    """The timepoint lines of the first model in a .txt, and its P-section atom values."""
    lines = txt.read_text().splitlines()
    try:
        start = lines.index("model 1:") + 1
    except ValueError:
        return None
    body: list[str] = []
    pvals: dict[str, bool] = {}
    in_p = False
    for line in lines[start:]:
        if (
            line == "---"
            or ": " in line
            and ("predicates" in line)
            or line.startswith(("encoding ", "solution ", "total "))
        ):
            break
        if line == "P":
            in_p = True
            continue
        if in_p:
            atom = line.rstrip(".")
            if atom.startswith("!"):
                pvals[atom[1:]] = False
            else:
                pvals[atom] = True
        else:
            body.append(line)
    return body, pvals


def check(exp: Expected) -> tuple[bool, str, float, int, int]:
    """Run one example; return (ok, message, seconds, variables, clauses)."""
    from seecer.dec.model import listing_lines
    from seecer.dec.reasoner import load_domain, run

    cwd = os.getcwd()
    os.chdir(SHARED)
    try:
        start = time.perf_counter()
        dom = load_domain(exp.file, [str(SHARED)])
        result = run(dom, 10, explain=False)
        seconds = time.perf_counter() - start
    finally:
        os.chdir(cwd)
    nvars, nclauses = result.encoding.num_vars, len(result.encoding.clauses)
    got = result.count
    if exp.count == 10:
        if got < 10:
            return False, f"expected at least 10 models, got {got}", seconds, nvars, nclauses
    elif got != exp.count:
        return False, f"expected {exp.count} models, got {got}", seconds, nvars, nclauses
    if exp.count == 1:
        ref = reference_listing(SHARED / exp.file.replace(".e", ".txt"))
        if ref is not None:
            body, pvals = ref
            lines = listing_lines(
                result.models[0],
                dom.option_on("timediff"),
                dom.option_on("showpred"),
            )
            mine = lines[: lines.index("P")] if "P" in lines else lines
            if mine != body:
                import difflib

                diff = "\n".join(
                    difflib.unified_diff(body, mine, "reference", "seecer", lineterm="")
                )
                return False, "listing differs:\n" + diff, seconds, nvars, nclauses
            values = {}
            for line in lines[lines.index("P") + 1 :] if "P" in lines else []:
                a = line.rstrip(".")
                values[a.lstrip("!")] = not a.startswith("!")
            for line in mine:
                a = line.rstrip(".")
                if "(" in a and a.endswith(")") and a[0] not in "+-":
                    values.setdefault(a.lstrip("!"), not a.startswith("!"))
            wrong = [
                a
                for a, v in pvals.items()
                if values.get(a, None) not in (v,) and not (v is False and a not in values)
            ]
            if wrong:
                return False, f"P atoms differ: {wrong[:5]}", seconds, nvars, nclauses
    return True, f"{got} models", seconds, nvars, nclauses


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
    pattern = argv[1] if len(argv) > 1 else ""
    ok = 0
    total = 0
    for exp in expected_examples():
        if pattern not in exp.file:
            continue
        total += 1
        try:
            good, msg, secs, nv, nc = check(exp)
        except Exception as exc:  # noqa: BLE001 - report and go on
            good, msg, secs, nv, nc = False, f"{type(exc).__name__}: {exc}", 0.0, 0, 0
        ok += good
        print(f"{'OK ' if good else 'BAD'} {exp.file} {secs:.2f}s {nv}v {nc}c {msg}", flush=True)
    print(f"conformance: {ok}/{total}")
    return 0 if ok == total else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
