"""Command line: `seecer dec` (DEC reasoner), more subcommands as layers land.

Exit codes: 0 done, 2 bad input (a located `file:line:col: message`), 70 an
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
    dec.add_argument(
        "-I",
        dest="include",
        action="append",
        default=[],
        metavar="DIR",
        help="directory searched by `load` after the including file's own (repeatable)",
    )
    dec.add_argument(
        "--models", type=int, default=10, metavar="N", help="most models to list (0: all)"
    )
    dec.add_argument("--json", action="store_true", help="print one JSON object")
    dec.add_argument(
        "--solver", default="cadical153", help="PySAT solver name (default: cadical153)"
    )
    dec.set_defaults(func=_dec)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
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
