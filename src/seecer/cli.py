"""Command line: `seecer dec` (DEC reasoner), `seecer sequence` (action sequences).

Exit codes: 0 done (`sequence`: Safe), 1 `sequence`: Unsafe, 3 `sequence`: Unknown,
2 bad input (a located `file:line:col: message`), 70 an
internal error (reported without a traceback unless SEECER_DEBUG is set).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Sequence

from seecer.errors import SeecerError

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 70


def _dec(args: argparse.Namespace) -> int:
    from seecer.dec.reasoner import load_domain, run
    from seecer.dec.report import json_report, text_report

    if args.models < 0:
        raise SeecerError("--models must be 0 (all) or a positive number")
    dom = load_domain(args.file, args.include)
    for note in dom.warnings:
        print(note, file=sys.stderr)
    if dom.properties:
        print(
            f"note: {len(dom.properties)} safety/goal propert"
            f"{'y' if len(dom.properties) == 1 else 'ies'} ignored by `seecer dec` "
            "(`seecer sequence` and `seecer verify` check them)",
            file=sys.stderr,
        )
    result = run(dom, args.models, solver=args.solver)
    if args.json:
        print(json.dumps(json_report(result, args.solver), indent=2))
    else:
        print(text_report(result, args.solver))
    return EXIT_OK


def _sequence(args: argparse.Namespace) -> int:
    from seecer.dec.reasoner import load_domain
    from seecer.verify.report import json_report, text_report
    from seecer.verify.sequence import InconsistentSequence, verify_sequence

    dom = load_domain(args.file, args.include)
    try:
        result = verify_sequence(
            dom, args.actions, only=args.only, solver=args.solver, timeout=args.timeout
        )
    except InconsistentSequence as exc:
        for note in exc.warnings:
            print(note, file=sys.stderr)
        if args.json:
            print(json.dumps(exc.to_json(), indent=2))
        raise
    for note in result.warnings:
        print(note, file=sys.stderr)
    if args.json:
        print(json.dumps(json_report(result), indent=2))
    else:
        print(text_report(result))
    return result.verdict.exit_code


def _jobs(jobs: int, backend: str) -> int:
    """Worker processes for `verify --jobs`: forked workers share the grounded
    session, so they need `fork` (Linux, macOS) and the PySAT back end."""
    from seecer.verify import parallel

    if jobs < 0:
        raise SeecerError("--jobs: give a number of processes (0: one per core)")
    n = parallel.default_jobs() if jobs == 0 else jobs
    if n > 1 and (backend != "pysat" or not parallel.can_fork()):
        print(
            "note: --jobs needs the pysat back end and fork(); searching in one process",
            file=sys.stderr,
        )
        return 1
    return n


def _verify(args: argparse.Namespace) -> int:
    from seecer.dec.reasoner import load_domain
    from seecer.verify.binding import Binding
    from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan
    from seecer.verify.plan_report import json_report, text_report

    inputs: dict[str, str] = {}
    for item in args.input:
        name, sep, spec = item.partition("=")
        if not sep or not name or not spec:
            raise SeecerError(f"--input {item!r}: write NAME=SORT or NAME=VALUE")
        inputs[name] = spec
    spec = _cluster_spec(args)
    program = load_plan(args.plan)
    dom = load_domain(args.env, args.include)
    if "time" in dom.range_spans:
        print(
            f"{dom.range_spans['time']}: warning: `range time` ignored: "
            "the horizon comes from the plan's actions",
            file=sys.stderr,
        )
    options = PlanOptions(
        entry=args.entry,
        inputs=inputs,
        only=args.only or None,
        all=args.all,
        max_steps=args.max_steps,
        max_paths=args.max_paths,
        max_depth=args.max_depth,
        timeout=args.timeout,
        backend=args.backend,
        solver=args.solver,
        jobs=_jobs(args.jobs, args.backend),
        merge=not args.no_merge,
    )
    binding_path = args.binding
    if binding_path is None:
        beside = os.path.join(os.path.dirname(os.path.abspath(args.env)), "binding.toml")
        if os.path.exists(beside):
            binding_path = beside
            print(f"note: using the binding {os.path.relpath(beside)}", file=sys.stderr)
    verifier = PlanVerifier(program, dom, Binding.load(binding_path), options, domain_path=args.env)
    if spec is not None:
        from seecer.verify import cluster

        job = cluster.job_for(args.plan, args.env, binding_path, args.include, options, dom.files)
        result = cluster.verify(verifier, spec, job, args.connect_timeout)
    else:
        result = _run_with_progress(verifier)
    if result.inconsistency is not None:
        data = {"verdict": "inconsistent", "inconsistency": result.inconsistency}
        if args.json:
            print(json.dumps(data, indent=2))
        core = result.inconsistency.get("core") or []
        lines = "".join(f"\n  {c}" for c in core)
        raise SeecerError(
            f"the environment contradicts the plan's actions at timepoint "
            f"{result.inconsistency['time']} (actions {result.inconsistency['actions']}): "
            "every property would hold vacuously"
            + (f"; these sentences clash:{lines}" if core else "")
        )
    if args.json:
        print(json.dumps(json_report(result), indent=2))
    else:
        print(text_report(result))
    return result.verdict.exit_code


def _cluster_spec(args: argparse.Namespace):
    """`verify --cluster ADDRESS`, checked before anything is loaded (None without it)."""
    if args.cluster is None:
        return None
    from seecer.verify import cluster

    if args.jobs != 1:
        raise SeecerError("--jobs and --cluster exclude each other (local:N gives N workers)")
    if args.connect_timeout <= 0:
        raise SeecerError("--connect-timeout: give a number of seconds above 0")
    return cluster.parse_spec(args.cluster)


def _run_with_progress(verifier):
    """Run a plan verification, with a live display on a terminal (quiet otherwise)."""
    if not sys.stderr.isatty():
        return verifier.run()
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    console = Console(stderr=True)
    with Progress(
        SpinnerColumn(),
        TextColumn("[bold]verifying[/bold] {task.fields[paths]} paths"),
        TextColumn("depth {task.fields[depth]}"),
        TextColumn("{task.fields[calls]} solver calls"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as progress:
        task = progress.add_task("verify", total=None, paths=0, depth=0, calls=0)

        def update(paths: int, depth: int, calls: int) -> None:
            progress.update(task, paths=paths, depth=depth, calls=calls)

        verifier.progress = update
        return verifier.run()


def _add_include(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "-I",
        dest="include",
        action="append",
        default=[],
        metavar="DIR",
        help="directory searched by `load` after the including file's own (repeatable)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="seecer",
        description="Prove robot plans safe against a Discrete Event Calculus model, "
        "or show how they fail.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    dec = sub.add_parser(
        "dec",
        help="DEC reasoner: find the models of a .e domain description",
        description="Ground a .e file (Mueller's DEC reasoner language) to SAT and list "
        "its models in the DEC reasoner's format.",
    )
    dec.add_argument("file", help="the .e file")
    _add_include(dec)
    dec.add_argument(
        "--models", type=int, default=10, metavar="N", help="most models to list (0: all)"
    )
    dec.add_argument("--json", action="store_true", help="print one JSON object")
    dec.add_argument(
        "--solver", default="cadical153", help="PySAT solver name (default: cadical153)"
    )
    dec.set_defaults(func=_dec)

    seq = sub.add_parser(
        "sequence",
        help="verify a fixed action sequence against safety and goal properties",
        description="Check that a sequence of actions, executed from every initial state the "
        "environment allows, satisfies the environment's `safety` and `goal` properties. "
        "Exit codes: 0 Safe, 1 Unsafe (a counterexample is printed), 2 bad input or an "
        "environment inconsistent with the sequence, 3 Unknown (a limit was hit).",
    )
    seq.add_argument("file", metavar="ENV.e", help="the environment (.e) with its properties")
    seq.add_argument(
        "actions",
        nargs="*",
        metavar="ACTION",
        help="ground event terms, e.g. Left or PickUp(Robot1,Cup); action i happens at "
        "timepoint i-1",
    )
    _add_include(seq)
    seq.add_argument(
        "--only",
        action="append",
        default=None,
        metavar="NAME",
        help="check only this property (repeatable)",
    )
    seq.add_argument("--json", action="store_true", help="print one JSON object")
    seq.add_argument(
        "--timeout",
        type=float,
        default=None,
        metavar="SECONDS",
        help="give up (verdict Unknown, exit 3) when solving takes longer",
    )
    seq.add_argument(
        "--solver",
        default="glucose4",
        help="PySAT solver name (default: glucose4; CaDiCaL cannot be interrupted by --timeout)",
    )
    seq.set_defaults(func=_sequence)
    ver = sub.add_parser(
        "verify",
        help="verify a CPL plan against a DEC environment by symbolic execution",
        description="Execute a CRAM Plan Language plan symbolically against a .e environment "
        "and its safety/goal properties. Exit codes: 0 Safe, 1 Unsafe, 2 bad input or an "
        "environment inconsistent with the plan, 3 Unknown (a limit was hit).",
    )
    ver.add_argument("plan", help="the plan (.lisp)")
    ver.add_argument("--env", required=True, help="the environment (.e) with the properties")
    ver.add_argument("--entry", default="main", help="entry function (default: main)")
    ver.add_argument(
        "--input",
        action="append",
        default=[],
        metavar="NAME=SORT|VALUE",
        help="an entry parameter: symbolic over a DEC sort, or a concrete value (repeatable)",
    )
    ver.add_argument(
        "--binding",
        help="TOML file mapping designators and values to DEC symbols "
        "(default: binding.toml beside the environment, if there is one)",
    )
    _add_include(ver)
    ver.add_argument("--only", action="append", default=[], metavar="NAME")
    ver.add_argument("--all", action="store_true", help="collect every counterexample")
    ver.add_argument("--json", action="store_true", help="print one JSON object")
    ver.add_argument("--max-steps", type=int, default=100_000, help="evaluation steps per path")
    ver.add_argument("--max-paths", type=int, default=10_000, help="paths in total")
    ver.add_argument("--max-depth", type=int, default=200, help="timepoints per path")
    ver.add_argument("--timeout", type=float, default=None, metavar="SECONDS")
    ver.add_argument("--backend", choices=["pysat", "z3"], default="pysat")
    ver.add_argument("--solver", default="cadical153", help="PySAT solver name")
    ver.add_argument(
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help="search with N worker processes (0: one per core); same answer, less time",
    )
    ver.add_argument(
        "--cluster",
        metavar="ADDRESS",
        help="search on a Dask cluster: tcp://HOST:PORT (a running scheduler) or local:N "
        "(N local worker processes); needs seecer[cluster]; same answer as one process",
    )
    ver.add_argument(
        "--connect-timeout",
        type=float,
        default=10.0,
        metavar="SECONDS",
        help="how long --cluster waits for the scheduler (default: 10)",
    )
    ver.add_argument(
        "--no-merge",
        action="store_true",
        help="split the path at every symbolic branch and perform (slower; for comparison)",
    )
    ver.set_defaults(func=_verify)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run a command in a thread with a large stack: long formulas nest deeply."""
    import threading

    result: list[int] = [EXIT_INTERNAL]
    old_limit = sys.getrecursionlimit()
    old_size = threading.stack_size()

    def target() -> None:
        result[0] = _main(argv)

    try:
        threading.stack_size(512 * 1024 * 1024)
        sys.setrecursionlimit(max(old_limit, 200_000))
        worker = threading.Thread(target=target, name="seecer")
        worker.start()
        worker.join()
    finally:
        threading.stack_size(old_size)
        sys.setrecursionlimit(old_limit)
    return result[0]


def _main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return args.func(args)
        except SeecerError as exc:
            print(f"seecer: error: {exc}" if exc.span is None else str(exc), file=sys.stderr)
            return EXIT_BAD_INPUT
        except BrokenPipeError:
            return EXIT_OK
        except KeyboardInterrupt:
            print("seecer: interrupted", file=sys.stderr)
            return 130
        except Exception as exc:  # noqa: BLE001 - never show users a traceback
            if os.environ.get("SEECER_DEBUG"):
                raise
            print(f"seecer: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
            return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
