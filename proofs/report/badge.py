"""How a result's verdict is shown: one tone per outcome, the same in every section."""

from __future__ import annotations

from proofs.render.table import seed_note, verdict_text
from proofs.report.document import Badge
from proofs.results import Result, Verdict
from proofs.run.acceptance import Judgement


def tone(result: Result, judgement: Judgement) -> str:
    """pass: proved; info: a search found nothing; fail: fails the run; warn: a finding that does not."""
    if result.verdict is Verdict.proved:
        return "pass"
    if result.passes:
        return "info"
    if any(r is result for r in judgement.failing):
        return "fail"
    return "warn"


def label(result: Result, judgement: Judgement) -> str:
    """The verdict word, marked when an acceptance covers it, when it rests on samples only or
    when it depends on the seed."""
    if judgement.acceptance_for(result) is not None:
        seeds = seed_note(result)
        return f"{result.verdict.value} (accepted{', ' + seeds if seeds else ''})"
    return verdict_text(result)


def verdict_badge(result: Result, judgement: Judgement) -> Badge:
    """A badge for the result, its witness or message as hover text."""
    return Badge(label(result, judgement), tone(result, judgement), note(result))


def note(result: Result) -> str:
    """The witness in one line, else the message."""
    return result.witness_line() or result.message


def config_name(result: Result) -> str:
    """The configuration a result belongs to, or 'paper' for claims about the paper itself."""
    return result.variant or "paper"
