"""Command line: `seecer dec` (DEC reasoner), `seecer sequence` (action sequences).

Exit codes: 0 done (`sequence`: Safe), 1 `sequence`: Unsafe, 3 `sequence`: Unknown,
2 bad input (a located `file:line:col: message`), 70 an
internal error (reported without a traceback unless SEECER_DEBUG is set).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import signal
import sys
import threading
import time
import warnings
from collections.abc import Sequence

from seecer import stopping
from seecer.cli_args import (
    SEARCH_HELP,
    add_max_instances,
    check_search,
    grounding_limit,
    pipe_safe_stdout,
    search_type,
    validate,
)
from seecer.dec.budget import limited
from seecer.errors import SeecerError

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 70
EXIT_INTERRUPTED = 130


def _dec(args: argparse.Namespace) -> int:
    from seecer.dec.reasoner import load_domain, run
    from seecer.dec.report import text_report
    from seecer.report.shared_json import dec_json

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
    if _reports(args, lambda: _views().from_dec(result, args.solver)):
        pass
    elif args.json:
        print(json.dumps(dec_json(result, args.solver), indent=2))
    else:
        print(text_report(result, args.solver))
    return EXIT_OK


def _sequence(args: argparse.Namespace) -> int:
    from seecer.dec.reasoner import load_domain
    from seecer.report.shared_json import sequence_json
    from seecer.verify.report import text_report
    from seecer.verify.sequence import InconsistentSequence, verify_sequence

    actions, lines = _actions(args)
    dom = load_domain(args.file, args.include)
    try:
        result = verify_sequence(
            dom, actions, only=args.only, solver=args.solver, timeout=args.timeout
        )
    except InconsistentSequence as exc:
        for note in exc.warnings:
            print(note, file=sys.stderr)
        if args.json:
            print(json.dumps(exc.to_json(), indent=2))
            args.json_done = True
        raise
    for note in result.warnings:
        print(note, file=sys.stderr)
    code = result.verdict.exit_code
    if _reports(args, lambda: _views().from_sequence(result, lines, dom), code):
        pass
    elif args.json:
        print(json.dumps(sequence_json(result), indent=2))
    else:
        print(text_report(result))
    return code


def _actions(args: argparse.Namespace) -> tuple[list[str], dict[int, tuple[str, int]]]:
    """The actions of `seecer sequence`: the command line's, then those of
    `--actions FILE` (one per line; blank lines and `;` comments skipped), and
    where each file action is written (for reports)."""
    actions = list(args.actions)
    lines: dict[int, tuple[str, int]] = {}
    if args.actions_file is not None:
        try:
            with open(args.actions_file, encoding="utf-8") as fh:
                text = fh.read()
        except OSError as exc:
            raise SeecerError(f"--actions {args.actions_file}: {exc.strerror}") from None
        for number, raw in enumerate(text.splitlines(), start=1):
            item = raw.split(";", 1)[0].strip()
            if item:
                lines[len(actions)] = (args.actions_file, number)
                actions.append(item)
    return actions, lines


def _views():
    from seecer.report import view

    return view


def _reports(args: argparse.Namespace, make_view, exit_code: int = EXIT_OK) -> bool:
    """Write the `--html` report and the `--format sarif` log; True when one of
    them took stdout (`--html -`, SARIF), so the text or JSON report is not
    printed over it."""
    target = getattr(args, "html", None)
    sarif = getattr(args, "format", None) == "sarif"
    if target is None and not sarif:
        return False
    if sarif and target == "-":
        raise SeecerError("--html - and --format sarif both write to stdout: give --html FILE")
    view = make_view()
    if target is not None:
        from seecer.report.html import write_html

        write_html(view, target)
    if sarif:
        from seecer.report.sarif import sarif_log

        print(json.dumps(sarif_log(view, exit_code), indent=2))
    return target == "-" or sarif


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
    from seecer.report.shared_json import verify_json
    from seecer.verify.binding import Binding
    from seecer.verify.plan import PlanOptions, PlanVerifier
    from seecer.verify.plan_report import text_report

    started = time.perf_counter()
    inputs: dict[str, str] = {}
    for item in args.input:
        name, sep, spec = item.partition("=")
        if not sep or not name or not spec:
            raise SeecerError(f"--input {item!r}: write NAME=SORT or NAME=VALUE")
        inputs[name] = spec
    spec = _cluster_spec(args)
    check_search(args.search, args.jobs, spec is not None)
    from seecer.cpl.check import load_for_verify, plan_features

    features = plan_features(args.feature, args.no_feature)
    program, entry, externals = load_for_verify(args.plan, args.entry, features, args.strict)
    plan_reading = (args.entry, tuple(sorted(features)), args.strict)
    dom = load_domain(args.env, args.include)
    if "time" in dom.range_spans:
        print(
            f"{dom.range_spans['time']}: warning: `range time` ignored: "
            "the horizon comes from the plan's actions",
            file=sys.stderr,
        )
    options = PlanOptions(
        started=started,
        entry=entry,
        inputs=inputs,
        only=args.only or None,
        all=args.all,
        first=args.first,
        max_steps=args.max_steps,
        max_paths=args.max_paths,
        max_depth=args.max_depth,
        timeout=args.timeout,
        backend=args.backend,
        solver=args.solver,
        jobs=_jobs(args.jobs, args.backend),
        merge=not args.no_merge,
        allow_failure=args.allow_failure,
        search=args.search,
    )
    binding_path = args.binding
    if binding_path is None:
        beside = os.path.join(os.path.dirname(os.path.abspath(args.env)), "binding.toml")
        if os.path.exists(beside):
            binding_path = beside
            print(f"note: using the binding {os.path.relpath(beside)}", file=sys.stderr)
    binding = Binding.load(binding_path)
    for plan_file in args.plan:
        if not plan_file.endswith(".asd"):
            _lint(plan_file, dom, binding)
    verifier = PlanVerifier(program, dom, binding, options, domain_path=args.env)
    if binding.externals:
        from seecer.verify.externals import match

        verifier.external_specs = match(binding.externals, externals, str(binding_path))
    if spec is not None:
        from seecer.verify import cluster

        job = cluster.job_for(
            args.plan, args.env, binding_path, args.include, options, dom.files, plan_reading
        )
        result = cluster.verify(verifier, spec, job, args.connect_timeout)
    else:
        result = _run_with_progress(verifier)
    if result.inconsistency is not None:
        data = {"verdict": "inconsistent", "inconsistency": result.inconsistency}
        if args.json:
            print(json.dumps(data, indent=2))
            args.json_done = True
        from seecer.api import plan_inconsistency_message

        raise SeecerError(plan_inconsistency_message(result.inconsistency))
    code = result.verdict.exit_code
    if _reports(args, lambda: _views().from_plan(result, args.plan[0], args.env), code):
        pass
    elif args.json:
        print(json.dumps(verify_json(result), indent=2))
    else:
        print(text_report(result))
    return code


def _lint(plan_path: str, dom, binding) -> None:
    """Warn (stderr) about plan forms that are legal but likely mistakes."""
    from seecer.cpl.reader import read_file
    from seecer.verify.lints import lint_plan

    for warning in lint_plan(read_file(plan_path), dom, binding):
        print(warning, file=sys.stderr)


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


def _add_format(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--format",
        choices=["text", "json", "sarif"],
        default=None,
        help="output format (default: text; json is --json; sarif: a SARIF 2.1.0 log)",
    )


def _add_html(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--html",
        metavar="FILE",
        default=None,
        help="also write a self-contained HTML report to FILE ('-': to stdout, instead of "
        "the text report)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="seecer",
        description="Prove robot plans safe against a Discrete Event Calculus model, "
        "or show how they fail.",
    )
    from seecer import __version__

    parser.add_argument("--version", action="version", version=f"seecer {__version__}")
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
    _add_html(dec)
    add_max_instances(dec)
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
    seq.add_argument(
        "--actions",
        dest="actions_file",
        metavar="FILE",
        default=None,
        help="read the actions from FILE, one per line, after any given as arguments",
    )
    _add_format(seq)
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
    _add_html(seq)
    add_max_instances(seq)
    seq.set_defaults(func=_sequence)
    ver = sub.add_parser(
        "verify",
        help="verify a CPL plan against a DEC environment by symbolic execution",
        description="Execute a CRAM Plan Language plan symbolically against a .e environment "
        "and its safety/goal properties. Exit codes: 0 Safe, 1 Unsafe, 2 bad input or an "
        "environment inconsistent with the plan, 3 Unknown (a limit was hit).",
    )
    ver.add_argument(
        "plan", nargs="+", help="the plan: .lisp files read in order, or an ASDF system (.asd)"
    )
    ver.add_argument("--env", required=True, help="the environment (.e) with the properties")
    ver.add_argument(
        "--entry",
        default="main",
        help="entry function, pkg::name where needed (default: main, in the last package)",
    )
    _add_plan_reading(ver)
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
    ver.add_argument(
        "--only",
        action="append",
        default=[],
        metavar="NAME",
        help="check only this property (repeatable)",
    )
    ver.add_argument("--all", action="store_true", help="collect every counterexample")
    ver.add_argument(
        "--first",
        action="store_true",
        help="stop at the first counterexample (default: go on until every property "
        "that can fail has one)",
    )
    _add_format(ver)
    ver.add_argument(
        "--max-steps", type=int, default=100_000, help="evaluation steps per path (default: 100000)"
    )
    ver.add_argument(
        "--max-paths", type=int, default=10_000, help="paths in total (default: 10000)"
    )
    ver.add_argument(
        "--max-depth", type=int, default=1000, help="timepoints per path (default: 1000)"
    )
    ver.add_argument(
        "--timeout",
        type=float,
        default=None,
        metavar="SECONDS",
        help="bound the whole run: verdict Unknown when it is reached (default: none)",
    )
    ver.add_argument(
        "--allow-failure",
        action="store_true",
        help="do not check the built-in properties NoRuntimeError and NoUncaughtFailure",
    )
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
    ver.add_argument("--search", type=search_type, default="dfs", metavar="ORDER", help=SEARCH_HELP)
    ver.add_argument(
        "--no-merge",
        action="store_true",
        help="split the path at every symbolic branch and perform (slower; for comparison)",
    )
    _add_html(ver)
    add_max_instances(ver)
    ver.set_defaults(func=_verify)
    chk = sub.add_parser(
        "check",
        help="read, expand and check CPL plan files without an environment",
        description="List every problem of the plan files (file:line:col: message), then "
        "the externals (functions and globals defined in no file read), then a summary. "
        "Exit codes: 0 the code reachable from the entry (every function, without --entry) "
        "is supported, 2 otherwise.",
    )
    chk.add_argument("plan", nargs="+", help=".lisp files read in order, or a system .asd")
    chk.add_argument("--entry", default=None, help="check only what this function reaches")
    chk.add_argument("--json", action="store_true", help="print one JSON object")
    _add_plan_reading(chk)
    chk.set_defaults(func=_check)
    return parser


def _add_plan_reading(parser: argparse.ArgumentParser) -> None:
    """The flags of reading plan code: features for `#+`/`#-`, and --strict."""
    parser.add_argument(
        "--feature",
        action="append",
        default=[],
        metavar="NAME",
        help="add a feature for #+/#- (default: those of SBCL on Linux; repeatable)",
    )
    parser.add_argument(
        "--no-feature", action="append", default=[], metavar="NAME", help="remove a feature"
    )
    parser.add_argument(
        "--strict", action="store_true", help="externals (functions defined nowhere) are errors"
    )


def _check(args: argparse.Namespace) -> int:
    from seecer.cpl.check import check, plan_features

    features = plan_features(args.feature, args.no_feature)
    return check(args.plan, args.entry, features, args.strict, args.json)


# Stacks tried for the command's thread, largest first: long formulas nest deeply.
STACK_SIZES = (512 * 1024 * 1024, 64 * 1024 * 1024)


def main(argv: Sequence[str] | None = None) -> int:
    """Run a command in a thread with a large stack: long formulas nest deeply.
    Under a memory limit that leaves no room for it, a smaller stack is taken, and
    without any thread the command runs in this one."""

    result: list[int] = [EXIT_INTERNAL]
    old_limit = sys.getrecursionlimit()
    old_size = threading.stack_size()

    def target() -> None:
        # only this thread needs the big stack: threads the command starts (solver
        # and Ctrl-C timers) get the default one, also under a memory limit
        threading.stack_size(old_size)
        result[0] = _main(argv)

    try:
        sys.setrecursionlimit(max(old_limit, 200_000))
        for stack in STACK_SIZES:
            threading.stack_size(stack)
            worker = threading.Thread(target=target, name="seecer")
            try:
                with _sigint_stops(worker):
                    worker.start()
                    while worker.is_alive():
                        worker.join(0.1)
                break
            except RuntimeError:  # no room for that stack (a memory limit): a smaller one
                if worker.ident is not None:
                    raise
        else:  # no thread at all: run here, with this thread's stack
            threading.stack_size(old_size)
            sys.setrecursionlimit(old_limit)
            result[0] = _main(argv)
    finally:
        threading.stack_size(old_size)
        sys.setrecursionlimit(old_limit)
    if stopping.requested() == stopping.INTERRUPTED:
        stopping.reset()
        return EXIT_INTERRUPTED
    return result[0]


GRACE = 3.0  # seconds after Ctrl-C for the run to reach a safe point


@contextlib.contextmanager
def _sigint_stops(worker: threading.Thread):
    """Ctrl-C while `worker` runs: the first SIGINT asks it to stop at a safe point
    (it prints what it has; exit 130), and if it is not done within GRACE seconds
    (grounding, a solver call that cannot be interrupted) the process exits; a
    second SIGINT exits at once. Exiting with `os._exit` skips the interpreter's
    teardown, which would free native solvers another thread is still using."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def hard_exit() -> None:
        if worker.is_alive():
            sys.stdout.flush()
            print("seecer: interrupted", file=sys.stderr, flush=True)
            os._exit(EXIT_INTERRUPTED)

    def handler(signum, frame) -> None:
        if stopping.requested() == stopping.INTERRUPTED:
            hard_exit()
        stopping.request(stopping.INTERRUPTED)
        timer = threading.Timer(GRACE, hard_exit)
        timer.daemon = True
        timer.start()

    previous = signal.signal(signal.SIGINT, handler)
    _reset_after_first(signal.SIGINT)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _reset_after_first(signum: int) -> None:
    """Make the kernel reset the signal to its default action once it has been
    delivered (SA_RESETHAND), so that a second Ctrl-C ends the process even while
    a native solver call holds the interpreter lock (PySAT's CaDiCaL does), when
    no Python handler can run. Linux/glibc layout; elsewhere nothing is changed."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        class SigAction(ctypes.Structure):
            _fields_ = [
                ("handler", ctypes.c_void_p),
                ("mask", ctypes.c_ulong * 16),
                ("flags", ctypes.c_int),
                ("restorer", ctypes.c_void_p),
            ]

        libc = ctypes.CDLL(None, use_errno=True)
        action = SigAction()
        if libc.sigaction(signum, None, ctypes.byref(action)) != 0:
            return
        action.flags |= 0x80000000  # SA_RESETHAND
        libc.sigaction(signum, ctypes.byref(action), None)
    except (OSError, AttributeError, ValueError):
        return


def _main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    words = list(sys.argv[1:] if argv is None else argv)
    want_json = "--json" in words or any(
        w == "--format=json" or (w == "--format" and words[i + 1 : i + 2] == ["json"])
        for i, w in enumerate(words)
    )
    captured = io.StringIO()
    try:
        with contextlib.redirect_stderr(captured) if want_json else contextlib.nullcontext():
            args = parser.parse_args(argv)
    except SystemExit as exc:
        text = captured.getvalue()
        sys.stderr.write(text)
        code = int(exc.code or 0)
        if want_json and code == EXIT_BAD_INPUT:
            from seecer.report.shared_json import error_json

            last = text.strip().splitlines()[-1] if text.strip() else "error: bad arguments"
            print(json.dumps(error_json(SeecerError(last.split("error: ", 1)[-1]))))
        return code
    sys.stderr.write(captured.getvalue())
    if getattr(args, "format", None) == "json":
        args.json = True
    elif getattr(args, "format", None) == "sarif" and args.json:
        print("seecer: error: --json and --format sarif: choose one", file=sys.stderr)
        return EXIT_BAD_INPUT
    with warnings.catch_warnings(), pipe_safe_stdout():
        warnings.simplefilter("ignore")
        try:
            for note in validate(args):
                print(note, file=sys.stderr)
            with limited(grounding_limit(args)):
                return args.func(args)
        except SeecerError as exc:
            print(f"seecer: error: {exc}" if exc.span is None else str(exc), file=sys.stderr)
            if getattr(args, "json", False) and not getattr(args, "json_done", False):
                from seecer.report.shared_json import error_json

                print(json.dumps(error_json(exc), indent=2))
            return EXIT_BAD_INPUT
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
