"""The `seecer` command line's parser: its commands, flags and help texts (the
commands themselves are in `seecer.cli`; `cli_args` checks flag values)."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from seecer.cli_args import SEARCH_HELP, add_max_instances, search_type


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


def build_parser(
    handlers: dict[str, Callable[[argparse.Namespace], int]],
) -> argparse.ArgumentParser:
    """The parser; `handlers` gives the function of each command (dec, sequence,
    verify, check), set as the parsed arguments' `func`."""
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
    dec.set_defaults(func=handlers["dec"])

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
    seq.set_defaults(func=handlers["sequence"])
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
    ver.add_argument(
        "--merge-assignments",
        action="store_true",
        help="merge every branch whose sides assign variables or perform, even where the "
        "merge heuristic splits (a variable the plan decides on later); merging them where "
        "it pays is the default",
    )
    ver.add_argument(
        "--no-merge-assignments",
        action="store_true",
        help="merge only branches that compute a value, and symbolic performs (for comparison)",
    )
    _add_html(ver)
    add_max_instances(ver)
    ver.set_defaults(func=handlers["verify"])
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
    chk.set_defaults(func=handlers["check"])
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
