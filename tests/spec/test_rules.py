"""The one fold over the rule language: every backend is a complete algebra of it."""

from __future__ import annotations

import inspect
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import nav_impl.compile
import proofs.mutation
import proofs.smt.term
import proofs.symbolic.lower
from spec.derived import eq5_constants
from spec.params import PAPER
from spec.pipeline import eq5_distance
from spec.rules import (
    BACKENDS,
    Add,
    Algebra,
    Bearing,
    Cmp,
    Const,
    Div,
    Fold,
    Goal,
    Mul,
    Neg,
    Reading,
    Rebuild,
    Select,
    expr_text,
    nodes,
    pseudocode,
)
from spec.supervisor import VARIANTS, supervisor_tree

ROOT = Path(__file__).resolve().parents[2]

#: Backend name -> the module that defines (and instantiates) its algebra.
BACKEND_MODULES = {
    "outline": "spec/rules.py",
    "rebuild": "spec/rules.py",
    "pseudocode": "spec/rules.py",
    "scalar-python": "nav_impl/compile.py",
    "numpy": "nav_impl/compile.py",
    "z3": "proofs/smt/term.py",
    "mutation": "proofs/mutation/__init__.py",
    "sympy": "proofs/symbolic/lower.py",
}


def test_every_backend_is_registered() -> None:
    """The registry holds exactly the backends of the scalar, numpy, z3, sympy, mutation and printing forms."""
    assert nav_impl.compile and proofs.mutation and proofs.smt.term and proofs.symbolic.lower  # for their registrations
    assert set(BACKENDS) == set(BACKEND_MODULES)


@pytest.mark.parametrize("name", sorted(BACKEND_MODULES))
def test_backend_algebra_is_concrete(name: str) -> None:
    """Every registered backend algebra implements every node type (no abstract method left)."""
    cls = BACKENDS[name]
    assert issubclass(cls, Algebra) and not inspect.isabstract(cls), sorted(getattr(cls, "__abstractmethods__", ()))


def test_fold_rejects_an_object_that_is_not_a_node() -> None:
    """Folding something outside the node union fails loudly instead of being ignored."""
    with pytest.raises(AssertionError):
        Fold(Rebuild()).expr(1.5)  # type: ignore[arg-type]


@pytest.mark.parametrize("variant", VARIANTS)
def test_rebuild_is_the_identity(variant: str) -> None:
    """The identity fold rebuilds every variant's guarded tree equal to itself."""
    tree = supervisor_tree(variant, PAPER)
    assert Fold(Rebuild()).tree(tree) == tree


def test_constants_are_equal_only_bit_for_bit() -> None:
    """0.0 and -0.0 are different constants (a memoised fold must not merge them); NaN equals NaN."""
    assert Const(0.0) != Const(-0.0) and Const(float("nan")) == Const(float("nan"))


def test_pseudocode_has_a_line_for_every_node() -> None:
    """Every node path of the tree owns at least one pseudocode line."""
    tree = supervisor_tree("corrected", PAPER)
    assert {p for p, _ in nodes(tree)} == {p for p, _ in pseudocode(tree)}


def test_eq5_prints_in_the_paper_symbols() -> None:
    """The pipeline's Eq. 5 prints as the formula, products binding tighter than sums."""
    k, c = eq5_constants(PAPER)
    assert expr_text(eq5_distance(PAPER, 0)) == f"min(sqrt(d0 * d0 + {k[0]!r} + 2.0 * d0 * {c[0]!r}), R_th)"


def test_select_and_division_print_with_their_operands_grouped() -> None:
    """A quotient of a sum by a product keeps both groupings, and Select prints as c ? a : b."""
    e = Select(Cmp("<", Reading(1), Const(0.0)), Div(Add(Goal(), Bearing()), Mul(Const(2.0), Neg(Reading(1)))), Const(1.0))
    assert expr_text(e) == "(d1 < 0.0 ? (rho + xi) / (2.0 * -d1) : 1.0)"


# ---- the type checker catches a node type nobody handles ------------------------------------------

_NODE = '''

@dataclass(frozen=True)
class Throwaway:
    """A node type no backend knows."""


'''


def _patched_copy(tmp_path: Path, fold_case: bool) -> Path:
    """spec, nav_impl, proofs and navproof copied to ``tmp_path`` with a Throwaway expression node added to
    the union (and, with ``fold_case``, a fold case and an abstract algebra method for it)."""
    for pkg in ("spec", "nav_impl", "proofs", "navproof"):
        shutil.copytree(ROOT / pkg, tmp_path / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    rules = tmp_path / "spec" / "rules.py"
    text = rules.read_text()
    case = "            case _:\n                assert_never(node)"
    abstract = "    @abstractmethod\n    def dist("
    edits = [("\nExpr = (\n", _NODE + "Expr = Throwaway | (\n")]
    if fold_case:
        edits += [
            (abstract, "    @abstractmethod\n    def throwaway(self, node: Throwaway) -> E: ...\n" + abstract),
            (case, "            case Throwaway():\n                out = alg.throwaway(node)\n" + case),
        ]
    for old, new in edits:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    rules.write_text(text)
    return tmp_path


def _mypy_errors(root: Path) -> list[str]:
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", str(root / ".mypy_cache")],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=600,
    )
    return [line for line in run.stdout.splitlines() if ": error:" in line]


@pytest.mark.slow
def test_mypy_flags_a_new_node_in_the_fold(tmp_path: Path) -> None:
    """A node type added to the union but not to the fold is a type error at the fold's assert_never."""
    errors = _mypy_errors(_patched_copy(tmp_path, fold_case=False))
    assert any(e.startswith("spec/rules.py") and "assert_never" in e and "Throwaway" in e for e in errors), errors


@pytest.mark.slow
def test_mypy_flags_a_new_node_in_every_backend(tmp_path: Path) -> None:
    """Once the fold dispatches the new node, every backend module fails type checking until it handles it."""
    errors = _mypy_errors(_patched_copy(tmp_path, fold_case=True))
    flagged = {m for m in BACKEND_MODULES.values() if any(e.startswith(m) and "throwaway" in e for e in errors)}
    assert flagged == set(BACKEND_MODULES.values()), errors
