"""The report's banner: one overall verdict, the accepted risks counted and named before the
reader scrolls, never green unless nothing is refuted."""

from __future__ import annotations

from dataclasses import replace

from proofs.report.document import Note
from proofs.report.summary import summary_section
from proofs.results import Result, Verdict
from proofs.run.acceptance import Acceptance, signature
from tests.proofs.report.conftest import WITNESS, evidence, fuzz_details, result


def _collision(sensor: str = "ray") -> Result:
    return result(
        f"SIM-NO-COLLISION-{sensor.upper()}",
        Verdict.refuted,
        kind="fuzz",
        witness=WITNESS["fuzz"],
        details=fuzz_details(sensor=sensor),
    )


def _deadlock() -> Result:
    w = replace(WITNESS["fuzz"], outcome="deadlock", obstacle="", reason="stall: still for 3 s in state Pause", state="Pause")
    return result("SIM-NO-DEADLOCK-CONE", Verdict.refuted, kind="fuzz", witness=w, details=fuzz_details(sensor="cone"))


def _accept(*rs: Result) -> tuple[Acceptance, ...]:
    return tuple(Acceptance(s, "why", f"accept.toml: accept[{i}]") for i, r in enumerate(rs) if (s := signature(r)) is not None)


def _banner(results: list[Result], acceptances: tuple[Acceptance, ...] = ()) -> tuple[str, str]:
    note = summary_section(evidence(results, acceptances)).blocks[0]
    assert isinstance(note, Note)
    text = "".join(x if isinstance(x, str) else x.text for x in note.content)  # type: ignore[union-attr]
    return note.tone, text


def test_accepted_risks_banner_is_not_green() -> None:
    """A run whose refuted requirements are all accepted shows PASS WITH ACCEPTED RISKS in a warning tone."""
    rs = [_collision(), _deadlock(), result()]
    tone, text = _banner(rs, _accept(*rs))
    assert tone == "warn" and text.startswith("PASS WITH ACCEPTED RISKS")


def test_accepted_risks_banner_counts_kinds_and_sonar_models() -> None:
    """The banner says how many requirements are refuted, of which failure kinds, in which sonar models."""
    rs = [_collision("ray"), _collision("specular"), _deadlock(), result()]
    _, text = _banner(rs, _accept(*rs))
    assert "3 of 4 requirements are refuted" in text and "2 collision (ray, specular), 1 deadlock (cone)" in text


def test_banner_never_says_all_requirements_hold_when_some_are_refuted() -> None:
    """With accepted findings the banner does not claim the requirements hold."""
    rs = [_collision(), result()]
    assert "hold" not in _banner(rs, _accept(*rs))[1]


def test_pass_banner_counts_the_only_not_refuted() -> None:
    """A PASS banner is green and says how many requirements are only not_refuted (not proved)."""
    tone, text = _banner([result(), result("SIM-NO-COLLISION-RAY", Verdict.not_refuted, kind="fuzz", details=fuzz_details())])
    assert tone == "pass" and text.startswith("PASS ") and "1 proved and 1 only not_refuted" in text


def test_run_without_requirements_banner_is_not_a_pass() -> None:
    """A run that selects no requirement says so and is not a PASS."""
    tone, text = _banner([result("EQ-3", Verdict.proved, kind="symbolic", variant=None, role="audit")])
    assert tone != "pass" and text.startswith("NO REQUIREMENTS") and "selected no requirement" in text


def test_new_class_banner_fails() -> None:
    """A collision of another obstacle type than the accepted one makes the banner FAIL."""
    accepted = _accept(_collision())
    r = replace(_collision(), witness=replace(WITNESS["fuzz"], obstacle="1:segment"))
    tone, text = _banner([r], accepted)
    assert tone == "fail" and text.startswith("FAIL")
