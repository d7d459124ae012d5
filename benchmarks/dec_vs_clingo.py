"""seecer's DEC reasoner against clingo on the ECASP benchmark problems.

    python benchmarks/dec_vs_clingo.py [--only NAME]... [--timeout S] [--json] [--ecasp DIR]

For every problem in benchmarks-ecasp/*.e that has a clingo encoding
(benchmarks/clingo_runner.INSTANCES), run seecer and clingo on it, one after the
other in the same invocation, each in a fresh child process, up to the first model:

- seecer: benchmarks/_seecer_worker.py, load_domain(file) + run(domain, 1);
- clingo: benchmarks/_clingo_worker.py, load + ground + solve (clingo_runner.run_clingo).

Both "seconds" are wall time from reading the problem to the first model,
measured inside the child (interpreter start-up and imports excluded); both "MB"
are the child's peak RSS (ru_maxrss, whole process including the interpreter:
about 18 MB for bare Python + clingo, about 35 MB for Python + seecer + lark + pysat).

Prints the machine and a table: problem, horizon, seecer s, clingo s, ratio
(seecer/clingo), seecer MB, clingo MB, variables and clauses (seecer's CNF),
clingo atoms/rules, and "agree" (both SAT or both UNSAT).  Exit status 1 if some
problem's satisfiability disagrees, 0 otherwise (a timeout is not a disagreement).
``--json`` prints a list with one object per problem instead.

Python API: ``compare(names, timeout) -> list[dict]``, ``run_seecer(e_file, timeout)``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.clingo_runner import INSTANCES, run_clingo  # noqa: E402
from benchmarks.machine import cpu_name  # noqa: E402

HERE = Path(__file__).resolve().parent
SEECER_WORKER = HERE / "_seecer_worker.py"


def _default_dec_root() -> Path:
    for cand in (HERE.parent.parent / "shared" / "dec-reasoner", Path("/work/shared/dec-reasoner")):
        if cand.is_dir():
            return cand
    return HERE.parent.parent / "shared" / "dec-reasoner"


DEC_ROOT = _default_dec_root()
ECASP = DEC_ROOT / "benchmarks-ecasp"


# ---------------------------------------------------------------- running


def run_seecer(
    e_file: Path | str,
    timeout: float | None = 600.0,
    *,
    include: list[str] | None = None,
    profile: str | None = None,
    max_models: int = 1,
) -> dict[str, Any]:
    """Load + ground + solve one .e file up to its first model, in a child process.

    Returns {"satisfiable", "seconds", "load_seconds", "encode_seconds",
    "solve_seconds", "peak_mb", "base_mb", "variables", "clauses", "horizon",
    "timeout"}; on timeout the measurements are None and "timeout" is True.
    """
    req = {
        "file": str(e_file),
        "include": include if include is not None else [str(DEC_ROOT)],
        "max_models": max_models,
    }
    if profile:
        req["profile"] = profile
    proc = subprocess.Popen(
        [sys.executable, str(SEECER_WORKER), json.dumps(req)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return {
            "satisfiable": None,
            "timeout": True,
            "seconds": float(timeout or 0),
            "peak_mb": None,
            "variables": None,
            "clauses": None,
            "horizon": None,
        }
    if proc.returncode != 0:
        raise RuntimeError(f"seecer worker failed on {e_file} (rc={proc.returncode}):\n{err}")
    res = json.loads(out.strip().splitlines()[-1])
    res["timeout"] = False
    return res


def _natural_key(name: str) -> tuple:
    m = re.match(r"^(.*?)(\d+)$", name)
    return (m.group(1), int(m.group(2))) if m else (name, 0)


def problem_names(only: list[str] | None = None, ecasp: Path = ECASP) -> list[str]:
    """Stems of the benchmark .e files that have a clingo encoding, filtered by substrings."""
    stems = sorted((p.stem for p in ecasp.glob("*.e")), key=_natural_key)
    missing = [s for s in stems if s not in INSTANCES]
    if missing:
        print(f"note: no clingo encoding for {', '.join(missing)}; skipped", file=sys.stderr)
    names = [s for s in stems if s in INSTANCES]
    if only:
        names = [n for n in names if any(o.lower() in n.lower() for o in only)]
    return names


def _agree(a: bool | None, b: bool | None) -> bool | None:
    return None if a is None or b is None else a == b


def compare_one(
    name: str,
    e_file: Path,
    timeout: float | None,
    *,
    clingo_problem: str | None = None,
    include: list[str] | None = None,
    clingo_fn=None,
) -> dict[str, Any]:
    """Run both systems on one problem; one result row.

    clingo_fn(timeout) -> run_clingo-like dict replaces the INSTANCES lookup (sweep).
    """
    s = run_seecer(e_file, timeout, include=include)
    if clingo_fn is not None:
        c = clingo_fn(timeout)
    else:
        c = run_clingo(clingo_problem or name, e_file, timeout=timeout)
    ratio = None
    if not s["timeout"] and not c["timeout"] and c["seconds"] > 0:
        ratio = s["seconds"] / c["seconds"]
    return {
        "problem": name,
        "horizon": s.get("horizon") if s.get("horizon") is not None else c.get("maxtime"),
        "clingo_horizon": c.get("maxtime"),
        "seecer_s": None if s["timeout"] else s["seconds"],
        "clingo_s": None if c["timeout"] else c["seconds"],
        "ratio": ratio,
        "seecer_mb": s["peak_mb"],
        "clingo_mb": c["peak_mb"],
        "variables": s["variables"],
        "clauses": s["clauses"],
        "clingo_atoms": c.get("atoms"),
        "clingo_rules": c.get("rules"),
        "seecer_sat": s["satisfiable"],
        "clingo_sat": c["satisfiable"],
        "agree": _agree(s["satisfiable"], c["satisfiable"]),
        "seecer_timeout": s["timeout"],
        "clingo_timeout": c["timeout"],
        "seecer_load_s": s.get("load_seconds"),
        "seecer_encode_s": s.get("encode_seconds"),
        "seecer_solve_s": s.get("solve_seconds"),
        "seecer_base_mb": s.get("base_mb"),
        "clingo_ground_s": c.get("ground_seconds"),
        "clingo_solve_s": c.get("solve_seconds"),
        "clingo_base_mb": c.get("base_mb"),
    }


def compare(
    names: list[str], timeout: float | None = 600.0, ecasp: Path = ECASP, progress: bool = False
) -> list[dict[str, Any]]:
    rows = []
    for i, name in enumerate(names, 1):
        if progress:
            print(f"[{i}/{len(names)}] {name}", file=sys.stderr, flush=True)
        rows.append(compare_one(name, ecasp / f"{name}.e", timeout))
    return rows


# ---------------------------------------------------------------- machine


def machine_info() -> dict[str, str]:
    cpu = cpu_name()
    mem = ""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                mem = f"{int(line.split()[1]) / 1024 / 1024:.0f} GB"
                break
    except OSError:
        pass
    from importlib.metadata import PackageNotFoundError, version

    def ver(pkg: str) -> str:
        try:
            return version(pkg)
        except PackageNotFoundError:
            return "?"

    try:
        import clingo

        clingo_v = clingo.__version__
    except ImportError:
        clingo_v = "not installed"
    return {
        "cpu": cpu,
        "cores": str(os.cpu_count()),
        "memory": mem,
        "python": platform.python_version(),
        "seecer": ver("seecer"),
        "python-sat": ver("python-sat"),
        "clingo": clingo_v,
    }


def machine_line(info: dict[str, str] | None = None) -> str:
    i = info or machine_info()
    return (
        f"machine: {i['cpu']}, {i['cores']} cores, {i['memory']} RAM; Python {i['python']}; "
        f"seecer {i['seecer']} (python-sat {i['python-sat']}, CaDiCaL 1.5.3); "
        f"clingo {i['clingo']}"
    )


# ---------------------------------------------------------------- output


def fmt(v: Any, kind: str = "") -> str:
    if v is None:
        return "-"
    if kind == "s":
        return f"{v:.3f}"
    if kind == "mb":
        return f"{v:.1f}"
    if kind == "ratio":
        return f"{v:.2f}"
    if kind == "agree":
        return "yes" if v else "NO"
    if kind == "sat":
        return "SAT" if v else "UNSAT"
    return str(v)


def print_table(
    title: str, columns: list[tuple[str, str, str]], rows: list[dict], file=None
) -> None:
    """columns: (key, header, kind). Rich table on a terminal, Markdown-aligned text otherwise."""
    import io

    from rich import box
    from rich.console import Console
    from rich.table import Table

    out = file or sys.stdout
    tty = out.isatty()
    buf = None if tty else io.StringIO()
    console = Console(
        file=out if tty else buf,
        force_terminal=tty,
        width=None if tty else 250,
        no_color=not tty,
        highlight=False,
    )
    tab = Table(
        title=title if tty else None, box=box.ROUNDED if tty else box.MARKDOWN, title_justify="left"
    )
    for key, head, _kind in columns:
        tab.add_column(head, justify="left" if key == "problem" else "right", no_wrap=True)
    for r in rows:
        cells = []
        for key, _, kind in columns:
            txt = fmt(r.get(key), kind)
            if key.endswith("_s") and r.get(key.replace("_s", "_timeout")):
                txt = "timeout"
            cells.append(txt)
        tab.add_row(*cells)
    console.print(tab)
    if buf is not None:  # plain text: no padding lines, no trailing blanks
        lines = [ln.rstrip() for ln in buf.getvalue().splitlines()]
        out.write(title + "\n" + "\n".join(ln for ln in lines if ln) + "\n")
        out.flush()


COLUMNS = [
    ("problem", "problem", ""),
    ("horizon", "horizon", ""),
    ("seecer_s", "seecer s", "s"),
    ("clingo_s", "clingo s", "s"),
    ("ratio", "ratio s/c", "ratio"),
    ("seecer_mb", "seecer MB", "mb"),
    ("clingo_mb", "clingo MB", "mb"),
    ("variables", "variables", ""),
    ("clauses", "clauses", ""),
    ("clingo_atoms", "clingo atoms", ""),
    ("clingo_rules", "clingo rules", ""),
    ("agree", "agree", "agree"),
]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--only",
        action="append",
        metavar="NAME",
        help="run only problems whose name contains NAME (repeatable)",
    )
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per run (default 600)")
    ap.add_argument("--json", action="store_true", help="print a JSON list instead of a table")
    ap.add_argument("--ecasp", type=Path, default=ECASP, help="benchmarks-ecasp directory")
    args = ap.parse_args(argv)
    names = problem_names(args.only, args.ecasp)
    if not names:
        print("no problem selected", file=sys.stderr)
        return 2
    info = machine_info()
    if not args.json:
        print(machine_line(info), flush=True)
    rows = compare(names, args.timeout, args.ecasp, progress=not args.json and sys.stderr.isatty())
    bad = [r["problem"] for r in rows if r["agree"] is False]
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print_table(
            "seecer vs clingo, ECASP benchmarks, first model "
            "(wall s from reading the problem; peak RSS MB of the child process)",
            COLUMNS,
            rows,
        )
        timeouts = [r["problem"] for r in rows if r["seecer_timeout"] or r["clingo_timeout"]]
        if timeouts:
            print(f"timeout (> {args.timeout:g} s): {', '.join(timeouts)}")
        ratios = [r["ratio"] for r in rows if r["ratio"] is not None]
        tot_s = sum(r["seecer_s"] or 0 for r in rows)
        tot_c = sum(r["clingo_s"] or 0 for r in rows)
        print(
            f"total: seecer {tot_s:.2f} s, clingo {tot_c:.2f} s; "
            f"seecer faster on {sum(x <= 1.0 for x in ratios)}/{len(ratios)} problems"
        )
    if bad:
        print(f"DISAGREE on satisfiability: {', '.join(bad)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
