"""The ``navproof`` command: ``main(argv) -> int`` with one module per subcommand.

Exit codes: 0 every selected requirement holds, 1 some does not, 2 a usage or input error
(one line on stderr, never a traceback).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import NoReturn

from proofs import __version__
from spec.errors import NavproofError


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(
            2,
            f"navproof: error: {message} (see 'navproof {self.prog.split()[-1]} --help')\n"
            if " " in self.prog
            else f"navproof: error: {message} (see 'navproof --help')\n",
        )


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every subcommand registered."""
    from proofs.cli import check, decide, fuzz, prove, replay, simulate

    parser = _Parser(prog="navproof", description="Verification toolkit for the region-partition sonar controller.")
    parser.add_argument("--version", action="version", version=f"navproof {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in (decide, prove, check, fuzz, replay, simulate):
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(list(argv) if argv is not None else None)
    except SystemExit as exc:
        return int(exc.code or 0)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args))
    except NavproofError as exc:
        print(f"navproof: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("navproof: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 1
