"""Accepted findings: a project TOML file that accepts named refuted requirements, with reasons.

A file holds ``[[accept]]`` tables::

    [[accept]]
    id = "SIM-NO-DEADLOCK-SPECULAR"  # obligation id, exactly as in results.json
    variant = "corrected"            # configuration the finding belongs to
    reason = "why the risk is accepted"

An accepted finding is reported under residual risks and does not fail the run. An acceptance
whose obligation ran but is no longer refuted is stale and fails the run, so the file cannot
silently outlive the finding it excuses. An acceptance for an obligation this run did not
include (another ``--variant``, a narrower ``--only``) is listed as not applicable.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from proofs.results import Result, Verdict
from spec.configs import CONFIGS
from spec.errors import InputError
from spec.tomlfile import read_toml

#: The project file ``navproof check`` reads when ``--accept`` is not given and it exists.
DEFAULT_FILE = "navproof-accept.toml"

_KEYS = ("id", "variant", "reason")


@dataclass(frozen=True)
class Acceptance:
    """One accepted finding: which obligation, for which configuration, and why."""

    id: str
    variant: str
    reason: str
    where: str = ""  # "FILE: accept[i]" for messages

    @property
    def key(self) -> str:
        """Short name for tables: ``ID (variant)``."""
        return f"{self.id} ({self.variant})"

    def covers(self, result: Result) -> bool:
        """Whether ``result`` is an outcome of the obligation this acceptance names."""
        return result.id == self.id and result.variant == self.variant


@dataclass(frozen=True)
class Judgement:
    """Results judged against acceptances: what fails the run and what is only reported."""

    failing: tuple[Result, ...]
    accepted: tuple[tuple[Result, Acceptance], ...]
    stale: tuple[tuple[Acceptance, tuple[Result, ...]], ...]
    not_applicable: tuple[Acceptance, ...]

    @property
    def exit_code(self) -> int:
        """0 when nothing fails the run, 1 otherwise."""
        return 1 if self.failing or self.stale else 0

    def acceptance_for(self, result: Result) -> Acceptance | None:
        """The acceptance that covers ``result``, if any."""
        for r, a in self.accepted:
            if r is result:
                return a
        return None


def judge(results: Sequence[Result], acceptances: Sequence[Acceptance]) -> Judgement:
    """Apply acceptances: a refuted result an acceptance covers no longer fails the run."""
    accepted: list[tuple[Result, Acceptance]] = []
    stale: list[tuple[Acceptance, tuple[Result, ...]]] = []
    not_applicable: list[Acceptance] = []
    for a in acceptances:
        outcomes = tuple(r for r in results if a.covers(r))
        findings = [r for r in outcomes if r.verdict is Verdict.refuted]
        if not outcomes:
            not_applicable.append(a)
        elif not findings:
            stale.append((a, outcomes))
        else:
            accepted.extend((r, a) for r in findings)
    excused = {id(r) for r, _ in accepted}
    failing = tuple(r for r in results if r.fails_run and id(r) not in excused)
    return Judgement(failing, tuple(accepted), tuple(stale), tuple(not_applicable))


def load_acceptances(path: str | Path) -> tuple[Acceptance, ...]:
    """Acceptances from a TOML file; any malformed entry is an InputError naming it."""
    return acceptances_from_dict(read_toml(path, "accept", InputError), str(Path(path)))


def acceptances_from_dict(data: Mapping[str, Any], where: str = "accept") -> tuple[Acceptance, ...]:
    """Acceptances from parsed TOML data (``{"accept": [{...}, ...]}``)."""
    unknown = sorted(set(data) - {"accept"})
    if unknown:
        raise InputError(f"{where}: {unknown[0]}={data[unknown[0]]!r}: unknown key (expected [[accept]] tables)")
    rows = data.get("accept", [])
    if not isinstance(rows, list):
        raise InputError(f"{where}: accept={rows!r}: expected an array of tables ([[accept]])")
    out: list[Acceptance] = []
    for i, row in enumerate(rows):
        name = f"{where}: accept[{i}]"
        if not isinstance(row, dict):
            raise InputError(f"{name}={row!r}: expected a table with keys {', '.join(_KEYS)}")
        for key in row:
            if key not in _KEYS:
                raise InputError(f"{name}.{key}={row[key]!r}: unknown key (allowed: {', '.join(_KEYS)})")
        for key in _KEYS:
            if key not in row:
                raise InputError(f"{name}.{key}=None: missing key")
        for key, value in row.items():
            if not isinstance(value, str) or not value.strip():
                raise InputError(f"{name}.{key}={value!r}: expected a non-empty string")
        if row["variant"] not in CONFIGS:
            raise InputError(f"{name}.variant={row['variant']!r}: expected one of {', '.join(CONFIGS)}")
        a = Acceptance(
            id=row["id"].strip(), variant=row["variant"], reason=" ".join(row["reason"].split()), where=f"{where}: accept[{i}]"
        )
        for b in out:
            if (a.id, a.variant) == (b.id, b.variant):
                raise InputError(f"{name}={a.key!r}: accepted twice (also {b.where.split(': ')[-1]})")
        out.append(a)
    return tuple(out)
