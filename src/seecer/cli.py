"""Command line: `seecer dec` (DEC reasoner), `seecer sequence` (action sequences).

Exit codes: 0 done (`sequence`: Safe), 1 `sequence`: Unsafe, 3 `sequence`: Unknown,
2 bad input (a located `file:line:col: message`), 70 an
internal error (reported without a traceback unless SEECER_DEBUG is set).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import io
import json
import os
import signal
import sys
import threading
import time
import warnings
from collections.abc import Sequence

from seecer import cli_parser, stopping
from seecer.cli_args import (
    check_search,
    grounding_limit,
    pipe_safe_stdout,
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
    view = functools.partial(_view, "from_dec", result, args.solver)
    _emit(args, _output("dec", result, solver=args.solver, make_view=view))
    return EXIT_OK


def _sequence(args: argparse.Namespace) -> int:
    from seecer.dec.reasoner import load_domain
    from seecer.verify.sequence import InconsistentSequence, verify_sequence

    actions, lines = _actions(args)
    dom = load_domain(args.file, args.include)
    only = _only(args.only, dom)
    try:
        result = verify_sequence(dom, actions, only=only, solver=args.solver, timeout=args.timeout)
    except InconsistentSequence as exc:
        for note in exc.warnings:
            print(note, file=sys.stderr)
        _emit_failure(args, _output("sequence_inconsistency", exc))
        raise
    for note in result.warnings:
        print(note, file=sys.stderr)
    code = result.verdict.exit_code
    view = functools.partial(_view, "from_sequence", result, lines, dom)
    _emit(args, _output("sequence", result, code, make_view=view))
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


def _view(builder: str, *args):
    """The report view of a result (`seecer.report.view.<builder>`), for HTML and SARIF."""
    from seecer.report import view

    return getattr(view, builder)(*args)


def _output(kind: str, result, exit_code: int = EXIT_OK, **more):
    from seecer.report.formats import Output

    return Output(kind, result, exit_code, **more)


def _stdout_format(args: argparse.Namespace) -> str:
    """The format of what goes to stdout: `--format sarif`, the HTML report for
    `--html -`, JSON for `--json`/`--format json`, else text."""
    if getattr(args, "format", None) == "sarif":
        return "sarif"
    if getattr(args, "html", None) == "-":
        return "html"
    return "json" if getattr(args, "json", False) else "text"


def _emit(args: argparse.Namespace, out) -> None:
    """Write a command's result: the `--html FILE` report, then stdout's document
    in the format the flags choose (see `seecer.report.formats`)."""
    from seecer.report import formats

    target = getattr(args, "html", None)
    fmt = _stdout_format(args)
    if fmt == "sarif" and target == "-":
        raise SeecerError("--html - and --format sarif both write to stdout: give --html FILE")
    if target not in (None, "-"):
        from seecer.report.html import write_html

        write_html(out.view(), target)
    formats.write(fmt, out)


def _emit_failure(args: argparse.Namespace, out) -> None:
    """Write an inconsistency or an input error on stdout where the format has a
    document for it (`--json`: one object; text: none, the message is on stderr)."""
    from seecer.report import formats

    if formats.write("json" if getattr(args, "json", False) else "text", out):
        args.output_done = True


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
    from seecer.verify.plan import BUILTINS, PlanOptions, PlanVerifier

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
        only=_only(args.only, dom, BUILTINS),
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
        merge_assignments=not args.no_merge_assignments,
        merge_all=args.merge_assignments,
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
        _emit_failure(args, _output("plan_inconsistency", result))
        from seecer.api import plan_inconsistency_message

        raise SeecerError(plan_inconsistency_message(result.inconsistency))
    code = result.verdict.exit_code
    view = functools.partial(_view, "from_plan", result, args.plan[0], args.env)
    _emit(args, _output("plan", result, code, make_view=view))
    return code


def _only(only: list[str] | None, dom, builtins=()) -> list[str] | None:
    """The `--only` names to check; a name of no property is a warning (stderr)."""
    from seecer.verify.lints import only_lint

    kept, warnings = only_lint(dom, only, builtins)
    for warning in warnings:
        print(warning, file=sys.stderr)
    return kept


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


def build_parser() -> argparse.ArgumentParser:
    """The `seecer` argument parser, each command bound to its function here."""
    handlers = {"dec": _dec, "sequence": _sequence, "verify": _verify, "check": _check}
    return cli_parser.build_parser(handlers)


def _check(args: argparse.Namespace) -> int:
    from seecer.cpl.check import check_plan, plan_features

    features = plan_features(args.feature, args.no_feature)
    loaded, ok = check_plan(args.plan, args.entry, features, args.strict)
    if args.json:
        for w in loaded.warnings:
            print(f"{w.span}: warning: {w.message}" if w.span else f"warning: {w}", file=sys.stderr)
    _emit(args, _output("check", (loaded, ok)))
    return EXIT_OK if ok else EXIT_BAD_INPUT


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
            from seecer.report.json import error

            last = text.strip().splitlines()[-1] if text.strip() else "error: bad arguments"
            print(json.dumps(error(SeecerError(last.split("error: ", 1)[-1]))))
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
            if not getattr(args, "output_done", False):
                _emit_failure(args, _output("error", exc))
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
