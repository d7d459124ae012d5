"""Mutation testing of seecer's soundness-critical code: do the tests catch planted bugs?

    python benchmarks/mutation.py [--per-module N] [--seed S] [--budget SECONDS]
                                  [--only MODULE]... [--list] [--known] [--json FILE]

Each mutant is one small change to one module, of a fixed set of operators
(`OPERATORS`): a comparison flipped (`==`/`!=`, `<`/`<=`, `is`/`is not`, `in`/`not
in`), `and`/`or` swapped, a `not` dropped, a branch or loop condition negated, a
Boolean or integer constant changed, `+`/`-` swapped, a statement (a call, an
augmented assignment, a `raise`, a `continue`/`break`) replaced by `pass`. The
mutants of a module are found with the standard library's `ast` (no source
rewriting beyond the mutated node's own text), a seeded sample of `--per-module`
of them is taken, and each is run against the test files that concern its module
only (`TESTS`), with `-x` so a killed mutant stops at its first failing test.

A mutant is killed when the tests fail, or time out (three times the unmutated
run of all the selected tests, plus 30 s); it survives when they pass. The score
is killed / run. Mutants run one at a time on a copy of `src/` (the work tree is
never modified), with Hypothesis derandomised (`CI=true`), so a run is
reproducible for a given seed; `--budget` stops a run that takes too long.
Survivors are printed with their location and the mutated line: each is either
a missing test or an equivalent mutant (the README lists them, with the reason).

`--known` instead plants the eight soundness bugs of issue 17 (the mutants that
once survived the whole suite) and checks that each is now killed.

Why not mutmut: it mutates every function of the configured files (well over a
thousand mutants here) with no sampling, and each surviving mutant costs a full
run of the tests that cover it, minutes for the verifier's: far beyond a run that
fits in a bounded share of two cores. This script samples and chooses the tests
per module.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "seecer"

# The verifier's merge tests on the two biggest plans take most of that file's time.
_QUICK_MERGE = ["tests/test_merge.py", "-k", "not shelf_filling_mod2 and not shopping_demo"]
_VERIFY = ["tests/test_verify_guards.py", "tests/test_verify.py"]

# Per module: the pytest arguments that select the tests concerning it.
TESTS: dict[str, list[str]] = {
    "symex/engine.py": [
        "tests/test_symbolic_vs_concrete.py",
        "tests/test_symex_engine.py",
        *_VERIFY,
        *_QUICK_MERGE,
    ],
    "symex/merge.py": ["tests/test_symbolic_vs_concrete.py", *_VERIFY, *_QUICK_MERGE],
    "symex/values.py": [
        "tests/test_symbolic_vs_concrete.py",
        "tests/test_symex_engine.py",
        "tests/test_symex_search.py",
        *_VERIFY,
    ],
    "symex/knowledge.py": ["tests/test_symex_search.py", *_VERIFY],
    "symex/search.py": ["tests/test_symex_search.py", *_VERIFY],
    "verify/plan.py": [*_VERIFY, *_QUICK_MERGE],
    "verify/parallel.py": ["tests/test_symex_search.py", *_VERIFY],
    "dec/session.py": ["tests/test_session.py", "tests/test_verify.py"],
    "dec/encode.py": [
        "tests/test_oracle_dec.py",
        "tests/test_dec_units.py",
        "tests/test_session.py",
    ],
}

_COMPARE_SWAP: dict[type, type] = {
    ast.Eq: ast.NotEq,
    ast.NotEq: ast.Eq,
    ast.Lt: ast.LtE,
    ast.LtE: ast.Lt,
    ast.Gt: ast.GtE,
    ast.GtE: ast.Gt,
    ast.Is: ast.IsNot,
    ast.IsNot: ast.Is,
    ast.In: ast.NotIn,
    ast.NotIn: ast.In,
}
OPERATORS = ("compare", "boolop", "not", "condition", "constant", "binop", "statement")


@dataclass(frozen=True)
class Mutant:
    module: str  # relative to src/seecer
    line: int
    col: int  # characters, not bytes
    end_line: int
    end_col: int
    replacement: str
    operator: str

    @property
    def name(self) -> str:
        return f"{self.module}:{self.line}:{self.col + 1} {self.operator}"

    def apply(self, source: str) -> str:
        lines = source.splitlines(keepends=True)
        start = sum(len(x) for x in lines[: self.line - 1]) + self.col
        end = sum(len(x) for x in lines[: self.end_line - 1]) + self.end_col
        return source[:start] + self.replacement + source[end:]

    def shown(self, source: str) -> tuple[str, str]:
        """The original line and the mutated one."""
        before = source.splitlines()[self.line - 1].strip()
        after_lines = self.apply(source).splitlines()
        return before, after_lines[self.line - 1].strip()


def _chars(source_lines: list[str], line: int, col_bytes: int) -> int:
    """A column in characters from ast's UTF-8 byte offset."""
    return len(source_lines[line - 1].encode()[:col_bytes].decode())


class _Finder(ast.NodeVisitor):
    """Collects (node, replacement text, operator) for every mutation point."""

    def __init__(self) -> None:
        self.points: list[tuple[ast.AST, str, str]] = []
        self._skip_depth = 0

    def _add(self, node: ast.AST, text: str, operator: str) -> None:
        if not self._skip_depth:
            self.points.append((node, text, operator))

    def visit_FunctionDef(self, node: ast.FunctionDef) -> None:
        skip = node.name in ("__repr__", "__str__")  # how a value prints
        self._skip_depth += skip
        self.generic_visit(node)
        self._skip_depth -= skip

    visit_AsyncFunctionDef = visit_FunctionDef  # type: ignore[assignment]

    def visit_JoinedStr(self, node: ast.JoinedStr) -> None:
        return  # f-strings are messages

    def visit_AnnAssign(self, node: ast.AnnAssign) -> None:
        if node.value is not None:
            self.visit(node.value)

    def visit_arg(self, node: ast.arg) -> None:
        return  # annotations

    def visit_keyword(self, node: ast.keyword) -> None:
        if not isinstance(node.value, ast.Constant):  # strict=True, repr=False: options
            self.visit(node.value)

    def visit_Compare(self, node: ast.Compare) -> None:
        swap = _COMPARE_SWAP.get(type(node.ops[0]))
        if swap is not None:
            new = ast.Compare(node.left, [swap(), *node.ops[1:]], node.comparators)
            self._add(node, f"({ast.unparse(new)})", "compare")
        self.generic_visit(node)

    def visit_BoolOp(self, node: ast.BoolOp) -> None:
        other = ast.Or() if isinstance(node.op, ast.And) else ast.And()
        self._add(node, f"({ast.unparse(ast.BoolOp(other, node.values))})", "boolop")
        self.generic_visit(node)

    def visit_UnaryOp(self, node: ast.UnaryOp) -> None:
        if isinstance(node.op, ast.Not):
            self._add(node, f"({ast.unparse(node.operand)})", "not")
        self.generic_visit(node)

    def visit_BinOp(self, node: ast.BinOp) -> None:
        if isinstance(node.op, (ast.Add, ast.Sub)):
            other = ast.Sub() if isinstance(node.op, ast.Add) else ast.Add()
            self._add(node, f"({ast.unparse(ast.BinOp(node.left, other, node.right))})", "binop")
        self.generic_visit(node)

    def visit_Constant(self, node: ast.Constant) -> None:
        v = node.value
        if isinstance(v, bool):
            self._add(node, repr(not v), "constant")
        elif isinstance(v, int):
            self._add(node, repr(1 if v == 0 else 0 if v == 1 else v + 1), "constant")

    def _condition(self, test: ast.expr) -> None:
        if not isinstance(test, (ast.Compare, ast.UnaryOp, ast.Constant)):
            self._add(test, f"(not ({ast.unparse(test)}))", "condition")

    def visit_If(self, node: ast.If) -> None:
        self._condition(node.test)
        self.generic_visit(node)

    def visit_While(self, node: ast.While) -> None:
        self._condition(node.test)
        self.generic_visit(node)

    def visit_IfExp(self, node: ast.IfExp) -> None:
        self._condition(node.test)
        self.generic_visit(node)

    def generic_visit(self, node: ast.AST) -> None:
        """Every child (annotations and decorators left out); each statement of a
        block is also a candidate for removal."""
        for field_name, value in ast.iter_fields(node):
            if field_name in ("returns", "annotation", "decorator_list"):
                continue
            for item in value if isinstance(value, list) else [value]:
                if not isinstance(item, ast.AST):
                    continue
                if isinstance(item, ast.stmt):
                    self._statement(item)
                self.visit(item)

    def _statement(self, stmt: ast.stmt) -> None:
        if isinstance(stmt, ast.Expr):
            if isinstance(stmt.value, ast.Constant):
                return  # a docstring
            if isinstance(stmt.value, (ast.Call, ast.Await)):
                self._add(stmt, "pass", "statement")
        elif isinstance(stmt, (ast.AugAssign, ast.Raise, ast.Continue, ast.Break)):
            self._add(stmt, "pass", "statement")


def mutants_of(module: str) -> list[Mutant]:
    """Every mutant of one module (relative to src/seecer), in source order, each
    compiling and distinct."""
    source = (PACKAGE / module).read_text()
    lines = source.splitlines(keepends=True)
    finder = _Finder()
    finder.visit(ast.parse(source))
    out: list[Mutant] = []
    seen: set[str] = set()
    for node, text, operator in finder.points:
        m = Mutant(
            module,
            node.lineno,
            _chars(lines, node.lineno, node.col_offset),
            node.end_lineno or node.lineno,
            _chars(lines, node.end_lineno or node.lineno, node.end_col_offset or 0),
            text,
            operator,
        )
        mutated = m.apply(source)
        if mutated == source or mutated in seen:
            continue
        try:
            compile(mutated, module, "exec")
        except SyntaxError:
            continue
        seen.add(mutated)
        out.append(m)
    return out


def sample(modules: list[str], per_module: int, seed: int) -> list[Mutant]:
    """A seeded sample of each module's mutants, interleaved module by module (so a
    run cut by the budget still covers every module)."""
    rng = random.Random(seed)
    picks = []
    for module in modules:
        found = mutants_of(module)
        picks.append(rng.sample(found, min(per_module, len(found))))
    out = []
    for i in range(max((len(p) for p in picks), default=0)):
        out.extend(p[i] for p in picks if i < len(p))
    return out


# The eight soundness bugs of issue 17 that once survived the whole suite: (module,
# original text, planted text). Each must be killed by the tests of its module.
KNOWN: list[tuple[str, str, str, str]] = [
    ("merged() drops a test's failure options", "symex/merge.py",
     "    return out + failures\n", "    return out\n"),
    ("_truthy counts failure options as true", "symex/engine.py",
     "failed = [cond for v, cond in value.options if isinstance(v, Failed)]", "failed = []"),
    ("_lift drops a combination on which the native raises", "symex/engine.py",
     "                    result = Failed(exc)\n", "                    continue\n"),
    ("member: options without 'no earlier element matched'", "symex/engine.py",
     "options.append((lst[i:], conj((eq, *[negation(d) for d in earlier]))))",
     "options.append((lst[i:], eq))"),
    ("_forced takes the last open option without knowing it true", "verify/plan.py",
     "if len(left) == 1 and left[0][1] is True:", "if len(left) == 1:"),
    ("_verdict: no feasible path is Safe", "verify/plan.py",
     '        if ex.paths == 0:\n            self.reasons.append("no feasible path")\n'
     "            return Verdict.UNKNOWN\n", ""),
    ("parallel.merge: an incomplete task merged as complete", "verify/parallel.py",
     "            if not part.complete:\n                out.complete = False\n"
     "                out.stop_reason = part.stop_reason\n                return out\n", ""),
    ("encode: a generic Releases head keeps inertia", "dec/encode.py",
     "f[0] not in released_ctors and None not in released_ctors",
     "f[0] not in released_ctors"),
]  # fmt: skip


@dataclass
class Outcome:
    name: str
    status: str  # killed, timeout, survived
    seconds: float
    before: str = ""
    after: str = ""


class Runner:
    """Runs the tests of a module against a copy of src/ with one file replaced."""

    def __init__(self, workdir: Path) -> None:
        self.src = workdir / "src"
        shutil.copytree(ROOT / "src", self.src, ignore=shutil.ignore_patterns("__pycache__"))
        subprocess.run(
            [sys.executable, "-m", "compileall", "-q", str(self.src)], check=True
        )  # unmutated modules load from bytecode; a mutated one (newer) is compiled
        self.env = {
            **os.environ,
            "PYTHONPATH": str(self.src),
            "PYTHONDONTWRITEBYTECODE": "1",
            "CI": "true",
        }
        self.limit: float | None = None  # seconds a mutant's tests may take

    def tests(self, selection: list[str]) -> tuple[str, float]:
        """Run pytest on a selection: "passed", "failed" or "timeout", and the seconds."""
        cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *selection]
        start = time.perf_counter()
        try:
            proc = subprocess.run(
                cmd,
                cwd=ROOT,
                env=self.env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                stdin=subprocess.DEVNULL,
                timeout=self.limit,
            )
        except subprocess.TimeoutExpired:
            return "timeout", time.perf_counter() - start
        return ("passed" if proc.returncode == 0 else "failed"), time.perf_counter() - start

    def measure(self, modules: list[str]) -> tuple[bool, float]:
        """Run every test these modules need once, unmutated: do they pass, and in how
        long? A mutant's tests (a subset) may then take three times that, plus 30 s."""
        files: list[str] = []
        for module in modules:
            files += [a for a in TESTS[module] if a.endswith(".py") and a not in files]
        status, seconds = self.tests(files)
        self.limit = 3 * seconds + 30
        return status == "passed", seconds

    def run(self, module: str, mutated: str) -> tuple[str, float]:
        """One mutant: "killed", "timeout" or "survived", and the seconds taken."""
        target = self.src / "seecer" / module
        target.write_text(mutated)
        try:
            status, seconds = self.tests(TESTS[module])
        finally:
            shutil.copy2(PACKAGE / module, target)  # same mtime: its bytecode is valid again
        return {"passed": "survived", "failed": "killed"}.get(status, status), seconds


def _report(outcomes: list[Outcome], elapsed: float, out=sys.stdout) -> None:
    run = outcomes
    killed = [o for o in run if o.status in ("killed", "timeout")]
    survived = [o for o in run if o.status == "survived"]
    score = 100.0 * len(killed) / len(run) if run else 0.0
    timeouts = sum(o.status == "timeout" for o in run)
    print(
        f"\nmutation score: {len(killed)}/{len(run)} killed ({score:.1f}%), "
        f"{timeouts} by timeout; {elapsed:.0f} s",
        file=out,
    )
    by_module: dict[str, list[Outcome]] = {}
    for o in run:
        by_module.setdefault(o.name.split(":")[0], []).append(o)
    for module, items in by_module.items():
        k = sum(o.status != "survived" for o in items)
        print(f"  {module:20} {k}/{len(items)} killed", file=out)
    if survived:
        print(f"\nsurvivors ({len(survived)}):", file=out)
        for o in survived:
            print(f"  {o.name}\n      - {o.before}\n      + {o.after}", file=out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--per-module", type=int, default=10, help="mutants sampled per module")
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--budget", type=float, default=2100, help="stop after this many seconds")
    ap.add_argument("--only", action="append", choices=sorted(TESTS), help="only these modules")
    ap.add_argument("--list", action="store_true", help="count the mutants, run nothing")
    ap.add_argument("--known", action="store_true", help="plant the eight bugs of issue 17")
    ap.add_argument("--json", help="write the outcomes to this file")
    args = ap.parse_args(argv)
    modules = args.only or list(TESTS)

    if args.list:
        total = 0
        for module in modules:
            found = mutants_of(module)
            total += len(found)
            ops = {op: sum(m.operator == op for m in found) for op in OPERATORS}
            shown = ", ".join(f"{op} {n}" for op, n in ops.items() if n)
            print(f"{module:20} {len(found):4} mutants ({shown})")
        print(f"{'total':20} {total:4}")
        return 0

    start = time.perf_counter()
    outcomes: list[Outcome] = []
    with tempfile.TemporaryDirectory(prefix="seecer-mutation-") as tmp:
        runner = Runner(Path(tmp))
        needed = sorted({k[1] for k in KNOWN} if args.known else set(modules))
        ok, seconds = runner.measure(needed)
        if not ok:
            print("the tests fail without any mutation: nothing to measure", file=sys.stderr)
            return 2
        print(f"the tests pass unmutated in {seconds:.0f} s", flush=True)
        if args.known:
            return _known(runner)
        todo = sample(modules, args.per_module, args.seed)
        print(f"{len(todo)} mutants sampled (seed {args.seed})", flush=True)
        for i, m in enumerate(todo, 1):
            if time.perf_counter() - start > args.budget:
                print(f"budget of {args.budget:g} s used: {len(todo) - i + 1} mutants not run")
                break
            source = (PACKAGE / m.module).read_text()
            status, seconds = runner.run(m.module, m.apply(source))
            before, after = m.shown(source)
            outcomes.append(Outcome(m.name, status, round(seconds, 1), before, after))
            print(f"[{i}/{len(todo)}] {status:8} {seconds:6.1f} s  {m.name}", flush=True)
    elapsed = time.perf_counter() - start
    _report(outcomes, elapsed)
    if args.json:
        Path(args.json).write_text(json.dumps([asdict(o) for o in outcomes], indent=1) + "\n")
    return 0


def _known(runner: Runner) -> int:
    """Plant each bug of issue 17 and run its module's tests: all must be killed."""
    bad = 0
    for what, module, old, new in KNOWN:
        source = (PACKAGE / module).read_text()
        if source.count(old) != 1:
            print(f"not applicable (the code changed): {what} ({module})")
            continue
        status, seconds = runner.run(module, source.replace(old, new))
        bad += status == "survived"
        print(f"{status:8} {seconds:6.1f} s  {module}: {what}", flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
