"""``navproof prove``: run the symbolic and SMT obligations and print a verdict table."""

from __future__ import annotations

import argparse
import platform
import sys

from proofs import __version__
from proofs.obligation import select_obligations
from proofs.render.atomic import write_text_atomic
from proofs.render.junit import junit_xml
from proofs.render.table import results_table, summary_line, verdict_matrix
from proofs.results import Result, RunResults
from proofs.run.catalogue import proof_obligations
from proofs.run.runner import run_all
from spec.configs import SELECTIONS, Selected, select
from spec.errors import InputError
from spec.params import load_params


def register(sub: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "prove",
        help="prove the equations and supervisor properties",
        description="Run symbolic (sympy) and SMT (z3) obligations.",
    )
    p.add_argument("--variant", choices=list(SELECTIONS), default="corrected")
    p.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="obligation id patterns, e.g. 'EQ-*'")
    p.add_argument("--timeout", type=float, default=60.0, metavar="SECONDS", help="budget per obligation")
    p.add_argument("--params", help="TOML parameter file over each configuration's parameters")
    p.add_argument("--json", metavar="FILE", help="write results as JSON")
    p.add_argument("--junit", metavar="FILE", help="write results as JUnit XML")
    p.set_defaults(func=run)


def selection(variant: str, params_file: str | None) -> list[Selected]:
    """The selected configurations, each with ``--params`` applied over its own parameters."""
    sel = select(variant)
    if params_file is None:
        return sel
    return [Selected(s.config.with_params(load_params(params_file, s.config.params)), s.role) for s in sel]


def params_document(sel: list[Selected]) -> dict[str, object]:
    """The parameters of every selected configuration, for the results file."""
    return {
        s.config.name: {
            "variant": s.config.variant,
            "law": s.config.law,
            "policy": s.config.policy,
            "role": s.role,
            **s.config.params.to_dict(),
        }
        for s in sel
    }


def environment() -> dict[str, str]:
    """Versions of everything that produced the evidence."""
    import hypothesis
    import numpy
    import sympy

    out = {
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "sympy": sympy.__version__,
        "hypothesis": hypothesis.__version__,
        "platform": platform.platform(),
    }
    try:
        import z3

        out["z3"] = z3.get_version_string()
    except ImportError:  # pragma: no cover - z3-solver is a dependency
        out["z3"] = "missing"
    return out


def write_outputs(run: RunResults, json_file: str | None, junit_file: str | None) -> None:
    """Write the requested machine-readable files atomically."""
    if json_file:
        write_text_atomic(json_file, run.dumps())
    if junit_file:
        write_text_atomic(junit_file, junit_xml(run.results))


def _progress(stream):
    def show(ob, i, n, result: Result | None) -> None:
        if result is None and stream.isatty():
            stream.write(f"\r[{i + 1}/{n}] {ob.id} ({ob.variant or 'paper'}) ...".ljust(70))
            stream.flush()
        elif result is not None and stream.isatty():
            stream.write("\r" + " " * 70 + "\r")

    return show


def run(args: argparse.Namespace) -> int:
    """Execute ``prove``."""
    if not args.timeout > 0:
        raise InputError(f"timeout={args.timeout!r}: must be a positive number of seconds")
    sel = selection(args.variant, args.params)
    obligations = select_obligations(proof_obligations(sel), args.only)
    if not obligations:
        raise InputError(f"only={args.only!r}: no obligation matches")
    results = run_all(obligations, args.timeout, progress=_progress(sys.stderr))
    run_results = RunResults(tuple(results), params_document(sel), __version__, environment())
    print(results_table(results))
    if args.variant == "all":
        matrix = verdict_matrix([r for r in results if r.kind == "smt"])
        if matrix:
            print("\nverdict matrix (property x variant)\n" + matrix)
    print("\n" + summary_line(results))
    write_outputs(run_results, args.json, args.junit)
    return run_results.exit_code
