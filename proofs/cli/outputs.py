"""The machine-readable files of ``prove`` and ``fuzz``: ``--json FILE`` and ``--junit FILE``."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from proofs.results import RunResults


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add ``--json`` and ``--junit``."""
    p.add_argument("--json", metavar="FILE", help="write results as JSON")
    p.add_argument("--junit", metavar="FILE", help="write results as JUnit XML")


def validate(args: argparse.Namespace) -> None:
    """Check, before any work starts, that the files ``args`` asks for can be written."""
    from proofs.cli.paths import output_file

    for name in ("json", "junit"):
        if getattr(args, name) is not None:
            output_file(getattr(args, name), name)


def write(run: RunResults, args: argparse.Namespace) -> None:
    """Write the files that ``args`` asks for, each atomically."""
    from proofs.render.atomic import write_text_atomic
    from proofs.render.junit import junit_xml

    if args.json is not None:
        write_text_atomic(args.json, run.dumps())
    if args.junit is not None:
        write_text_atomic(args.junit, junit_xml(run.results))
