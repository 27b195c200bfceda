"""The ``navproof`` command: ``main(argv) -> int`` with one module per subcommand.

Each subcommand module registers its parser with light imports only and imports the heavy layers
(z3, sympy, numpy, hypothesis, rich) in its handler, so ``--help`` and ``--version`` start fast.
Exit codes: 0 every selected requirement holds, 1 some does not, 2 a usage or input error (one
line on stderr, never a traceback), 130 interrupted or terminated.
"""

from __future__ import annotations

import argparse
import re
import signal
import sys
from collections.abc import Sequence
from types import FrameType
from typing import Any, NoReturn

from proofs import __version__
from spec.errors import NavproofError

#: An argument that starts like a negative number (``-1``, ``-.5``, ``-inf``, ``-1,2``): a value.
_NUMBER_LIST = re.compile(r"^-(\d|\.\d|inf\b|nan\b)", re.IGNORECASE)


class _Formatter(argparse.ArgumentDefaultsHelpFormatter):
    """Help that shows an option's default wherever it has one worth showing."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if action.default is None or action.default is False or action.default == []:
            return action.help
        return super()._get_help_string(action)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors, exit code 2 and defaults in the help."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)
        # A value such as '-1,0.5,inf' (a number list starting negative) is a value, not an option:
        # argparse alone recognises only a single negative number.
        self._negative_number_matcher = _NUMBER_LIST

    def error(self, message: str) -> NoReturn:
        command = f"navproof {self.prog.split()[-1]}" if " " in self.prog else "navproof"
        # argparse quotes the user's words as typed: a carriage return or line separator in one
        # would break the one-line error, so unprintable characters are shown escaped.
        shown = "".join(c if c.isprintable() else repr(c)[1:-1] for c in message)
        self.exit(2, f"navproof: error: {shown} (see '{command} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every subcommand registered."""
    from proofs.cli import blackbox, campaign, check, decide, fuzz, mutate, prove, replay, simulate

    parser = _Parser(prog="navproof", description="Verification toolkit for the region-partition sonar controller.")
    parser.add_argument("--version", action="version", version=f"navproof {__version__}")
    parser.set_defaults(func=None)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in (decide, prove, check, fuzz, campaign, mutate, replay, simulate, blackbox):
        module.register(sub)
    return parser


def _terminated(signum: int, frame: FrameType | None) -> NoReturn:
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    try:
        parser = build_parser()
        args = parser.parse_args(list(argv) if argv is not None else None)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else 0 if exc.code is None else 2
    except KeyboardInterrupt:
        print("navproof: interrupted", file=sys.stderr)
        return 130
    if args.func is None:
        print("navproof: error: a command is required (see 'navproof --help')", file=sys.stderr)
        return 2
    # A terminated command unwinds like an interrupted one: staging removed, lanes stopped.
    previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        # No plugin scan here: the lookups that may name a plugin's contribution scan on a miss (navproof.plugins).
        return int(args.func(args))
    except NavproofError as exc:
        print(f"navproof: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("navproof: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 1
    finally:
        signal.signal(signal.SIGTERM, previous)
