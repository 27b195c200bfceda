"""A fuzz test of the tool itself: generated argv, scenario JSON, params TOML and accept TOML (valid,
near-valid and garbage) never crash, hang or print a traceback; an input error is one line, exit 2.

Every case is cheap (``decide``, ``simulate``/``replay`` on tiny worlds, ``--help``, argument errors,
``prove --only EQ-3``, ``check``/``fuzz`` refused before any work) and runs ``proofs.cli.main``
in-process under a wall limit enforced by SIGALRM, so a hang fails the case instead of the suite.
The crashes it found are kept as regression cases.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import FrameType

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from proofs.cli import main
from spec.configs import CONFIGS

#: Wall limit of one case: a guard against hangs, far above any case's cost even on a loaded machine.
CASE_LIMIT_S = 60.0

PARAM_KEYS = ("length_m", "width_m", "robot_radius_m", "security_distance_m", "threshold_m", "dbar_m", "period_s", "v_max_mps")
SENSOR_KEYS = ("x_m", "y_m", "height_m", "delta_rad")
VARIANTS = (*CONFIGS, *CONFIGS, *CONFIGS, "all", "bogus", "")


class _Hung(BaseException):
    """A case overran CASE_LIMIT_S (BaseException, so no ``except Exception`` in the tool swallows it)."""


def _alarm(signum: int, frame: FrameType | None) -> None:
    raise _Hung


@contextlib.contextmanager
def _wall_limit(seconds: float) -> Iterator[None]:
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def run_case(argv: list[str], limit_s: float = CASE_LIMIT_S) -> tuple[int, str, str]:
    """Run the CLI in-process on ``argv`` and assert the tool's contract; returns (code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    try:
        with _wall_limit(limit_s), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    except _Hung:
        pytest.fail(f"no answer within {limit_s:g} s: navproof {argv!r}")
    text = err.getvalue()
    assert code in (0, 1, 2), (argv, code, text)
    assert "Traceback" not in text, (argv, text)
    if code == 2:
        lines = text.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("navproof: error: "), (argv, text)
    return code, out.getvalue(), text


# -- values -------------------------------------------------------------------------------------

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
numbers = st.one_of(finite, st.floats(), st.integers(-(10**400), 10**400), st.sampled_from([0.0, -0.0, 1e308, -1e308, 5e-324]))
garbage_text = st.text(max_size=12)
number_token = st.one_of(
    numbers.map(repr), st.sampled_from(["nan", "inf", "-inf", "1e999", "", " ", "0x1", "1,", "--"]), garbage_text
)


def number_list(n: int) -> st.SearchStrategy[str]:
    """A comma-separated list: mostly ``n`` plausible numbers, else a near miss or garbage."""
    plausible = st.one_of(st.floats(0, 5).map(repr), st.sampled_from(["4", "0.5", "-1", "nan", "inf", "-inf", "1e308"]))
    exact = st.lists(plausible, min_size=n, max_size=n)
    near = st.lists(number_token, min_size=0, max_size=n + 2)
    return st.one_of(exact, exact, exact, near).map(",".join)


# -- files --------------------------------------------------------------------------------------


def toml_value(v: object) -> str:
    """``v`` as TOML (floats in TOML's own spelling of nan and inf)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return json.dumps(str(v))


toml_scalars = st.one_of(st.floats(), st.integers(-(2**63), 2**63 - 1), st.booleans(), garbage_text)
toml_values = st.one_of(toml_scalars, st.lists(toml_scalars, max_size=3))


@st.composite
def params_toml(draw: st.DrawFn) -> str:
    """Params files: top-level keys (known and unknown) with any values, and optional [[sensors]]."""
    keys = st.one_of(st.sampled_from(PARAM_KEYS), st.from_regex(r"[a-z_]{1,10}", fullmatch=True))
    body = draw(st.dictionaries(keys, toml_values, max_size=4))
    lines = [f"{k} = {toml_value(v)}" for k, v in body.items()]
    for _ in range(draw(st.sampled_from([0, 0, 1, 8]))):
        sensor = draw(st.dictionaries(st.sampled_from(SENSOR_KEYS), toml_values, max_size=4))
        lines += ["[[sensors]]", *(f"{k} = {toml_value(v)}" for k, v in sensor.items())]
    return "\n".join(lines) + "\n"


@st.composite
def accept_toml(draw: st.DrawFn) -> str:
    """Accept files: [[accept]] tables with known, misspelt or missing keys and any values."""
    lines = []
    for _ in range(draw(st.integers(0, 3))):
        row = {
            "id": draw(st.one_of(st.sampled_from(["SIM-NO-DEADLOCK-RAY", "SUP-TOTAL", "EQ-3", "NO-SUCH"]), garbage_text)),
            "variant": draw(st.one_of(st.sampled_from(list(CONFIGS)), garbage_text)),
            "reason": draw(st.one_of(st.just("accepted for the test"), garbage_text)),
        }
        keys = draw(st.lists(st.sampled_from([*row, "extra"]), unique=True, max_size=4))
        lines += ["[[accept]]", *(f"{k} = {json.dumps(row.get(k, 1))}" for k in keys)]
    return "\n".join(lines) + "\n"


point = st.lists(st.one_of(st.floats(-3, 3), numbers), min_size=2, max_size=2)


@st.composite
def polygon(draw: st.DrawFn) -> list[list[float]]:
    """A triangle or quadrilateral, degenerate ones included (zero width, a closing repeat of the first vertex)."""
    x, y = draw(st.floats(-3, 3)), draw(st.floats(-3, 3))
    w, h = draw(st.sampled_from([0.0, 1e-9]) | st.floats(0.05, 1)), draw(st.floats(0.0, 1))
    square, closed = draw(st.booleans()), draw(st.booleans())
    ring = [[x, y], [x + w, y], [x + w, y + h], *([[x, y + h]] if square else [])]
    return ring + ([[x, y]] if closed else [])


obstacle = st.one_of(
    st.fixed_dictionaries(
        {
            "type": st.just("circle"),
            "x_m": st.floats(-3, 3),
            "y_m": st.floats(-3, 3),
            "radius_m": st.one_of(st.floats(0.01, 1), numbers),
        }
    ),
    st.fixed_dictionaries({"type": st.just("segment"), "a": point, "b": point}).filter(lambda s: s["a"] != s["b"]),
    st.fixed_dictionaries({"type": st.just("polygon"), "vertices": polygon()}),
    st.fixed_dictionaries({"type": st.sampled_from(["circle", "square", ""]), "x_m": st.floats(-3, 3)}),
)


@st.composite
def scenario_json(draw: st.DrawFn) -> str:
    """Tiny scenarios (a second or two of simulated time), near-valid variants of them, or garbage."""
    doc: dict[str, object] = {
        "format": draw(st.sampled_from(["navproof-scenario"] * 9 + ["other"])),
        "format_version": draw(st.sampled_from([1] * 8 + [2, 0])),
        "variant": draw(st.sampled_from([*CONFIGS, *CONFIGS, "bogus"])),
        "start": draw(
            st.one_of(st.just([0.0, 0.0, 0.0]), st.lists(st.floats(-2, 2), min_size=3, max_size=3), st.lists(finite, max_size=4))
        ),
        "goal": draw(
            st.one_of(st.just([2.0, 0.0]), st.lists(st.floats(-3, 3), min_size=2, max_size=2), st.lists(finite, max_size=3))
        ),
        "limits": {"time_limit_s": draw(st.one_of(*[st.floats(0.1, 2.0)] * 5, st.sampled_from([0.0, -1.0, "x", 1e308])))},
        "world": {"obstacles": draw(st.lists(obstacle, max_size=3))},
    }
    dice = draw(st.integers(0, 9))
    if dice == 7:
        del doc[draw(st.sampled_from(sorted(doc)))]  # a missing key
    text = json.dumps(doc, allow_nan=True)
    return text[: len(text) // 2] if dice == 8 else draw(garbage_text) if dice == 9 else text


# -- argv ---------------------------------------------------------------------------------------


@st.composite
def argv_cases(draw: st.DrawFn, tmp: Path) -> list[str]:
    """An argv for one cheap command, with its files written under ``tmp``."""
    params = tmp / "params.toml"
    params.write_text(draw(st.one_of(params_toml(), st.just(""), st.just("period_s = 0.1\n"), garbage_text)), encoding="utf-8")
    accept = tmp / "accept.toml"
    accept.write_text(draw(accept_toml()), encoding="utf-8")
    scenario = tmp / "scenario.json"
    scenario.write_text(draw(scenario_json()), encoding="utf-8")
    outputs = st.sampled_from([str(tmp / "out.file")] * 4 + [str(tmp), str(tmp / "missing" / "x"), str(params / "x"), ""])
    variant = st.sampled_from(VARIANTS)

    command = draw(
        st.sampled_from(["decide"] * 3 + ["simulate"] * 3 + ["replay"] * 2 + ["prove", "check", "fuzz", "help", "garbage"])
    )
    argv: list[str]
    if command == "decide":
        argv = ["decide"]
        if draw(st.sampled_from([True] * 9 + [False])):  # sampled_from favours its first values
            argv += ["--ranges", draw(number_list(8))]
        if draw(st.booleans()):
            argv += ["--goal", draw(number_list(2))]
        if draw(st.booleans()):
            argv += ["--pose", draw(number_list(3))]
        if draw(st.booleans()):
            argv += ["--variant", draw(variant)]
        if draw(st.booleans()):
            argv += ["--law", draw(st.sampled_from(["eq16", "arc", "x"]))]
        if draw(st.booleans()):
            argv += ["--params", str(params)]
        if draw(st.booleans()):
            argv += ["--json"]
    elif command in ("simulate", "replay"):
        argv = [command, draw(st.sampled_from([str(scenario)] * 6 + [str(tmp / "none.json"), str(tmp)]))]
        if command == "simulate" and draw(st.booleans()):
            argv += ["--variant", draw(variant)]
        if command == "simulate" and draw(st.booleans()):
            argv += ["--sensor", draw(st.sampled_from(["ray", "cone", "specular"] * 3 + ["lidar"]))]
        if draw(st.booleans()):
            argv += ["--plot", draw(st.one_of(st.just(str(tmp / "plot.svg")), outputs))]
        if draw(st.booleans()):
            argv += ["--json"]
    elif command == "prove":
        argv = ["prove", "--only", "EQ-3", "--variant", draw(st.sampled_from(["corrected", "printed", "bogus"]))]
        if draw(st.booleans()):
            argv += ["--timeout", draw(st.one_of(number_token, st.just("30")))]
        if draw(st.booleans()):
            argv += ["--params", str(params)]
        for flag in ("--json", "--junit"):
            if draw(st.booleans()):
                argv += [flag, draw(outputs)]
    elif command in ("check", "fuzz"):
        # Refused before any work: the selection matches nothing, whatever else is valid.
        argv = [command, "--accept", str(accept)]
        if draw(st.booleans()):
            argv += ["--params", str(params)]
        if draw(st.booleans()):
            argv += ["--variant", draw(variant)]
        if command == "check":
            argv += ["--fast", "--out", draw(st.sampled_from([str(tmp / "report"), str(scenario)]))]
            if draw(st.booleans()):
                argv += ["--jobs", draw(st.one_of(st.integers(-2, 40).map(str), number_token))]
        else:
            argv += ["--save", draw(st.sampled_from([str(tmp / "saved"), str(scenario)])), "--examples", "1"]
        argv += ["--only", "NOTHING-MATCHES-*"]
    elif command == "help":
        argv = draw(st.sampled_from([["--help"], ["--version"], [], ["decide", "--help"], ["check", "-h"], ["replay"]]))
    else:
        tokens = st.one_of(garbage_text, st.sampled_from(["--json", "-x", "--", "check", "decide", "-1"]))
        # A bare `check` is a whole valid thorough run, no cheap case.
        argv = draw(st.lists(tokens, max_size=4).filter(lambda a: [t for t in a if t != "--"] != ["check"]))
    return argv


_HEALTH = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]


@settings(max_examples=60, deadline=None, suppress_health_check=_HEALTH)
@given(data=st.data())
def test_tool_never_crashes(tmp_path: Path, data: st.DataObject) -> None:
    """Any generated command line and input files: exit 0/1/2, no traceback, one line for 2, no hang."""
    argv = data.draw(argv_cases(tmp_path))
    code, _, err = run_case(argv)
    # The mix of commands, outcomes and errors, for --hypothesis-show-statistics.
    event(f"{argv[0] if argv else '-'} exit {code}")
    event(err.partition(":")[2].partition(":")[2][:30] if code == 2 else "no error")


@pytest.mark.slow
@settings(max_examples=1500, deadline=None, suppress_health_check=_HEALTH)
@given(data=st.data())
def test_tool_never_crashes_thoroughly(tmp_path: Path, data: st.DataObject) -> None:
    """The same property at a large budget."""
    run_case(data.draw(argv_cases(tmp_path)))


@settings(max_examples=3, deadline=None, suppress_health_check=_HEALTH)
@given(argv=st.lists(st.one_of(garbage_text, st.sampled_from(["decide", "--ranges", "-1,2", "--json", "prove"])), max_size=4))
def test_installed_entry_point_never_crashes(argv: list[str]) -> None:
    """The same contract through ``python -m proofs.cli`` in a subprocess (stdin closed, deadline polled)."""
    argv = [a for a in argv if "\0" not in a]
    proc = subprocess.run(
        [sys.executable, "-m", "proofs.cli", *argv],
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=CASE_LIMIT_S,
    )
    assert proc.returncode in (0, 1, 2) and "Traceback" not in proc.stderr, (argv, proc.stderr)
    if proc.returncode == 2:
        assert len(proc.stderr.strip().splitlines()) == 1, (argv, proc.stderr)


# -- the crashes this test found, kept as regression cases --

HEAD = (
    '"format": "navproof-scenario", "format_version": 1, "variant": "corrected", "goal": [2, 0], "limits": {"time_limit_s": 1.0}'
)
KNOWN = [
    pytest.param(
        "{" + HEAD + ', "start": [0, 0, 0], "world": {"obstacles": [{"type": ["circle"], "x_m": 1}]}}',
        id="obstacle-type-list",
    ),
    pytest.param(
        "{"
        + HEAD
        + ', "start": [0, 0, 0], "world": {"obstacles": [{"type": "polygon", "vertices": [[1,1],[2,1],[2,2],[1,1]]}]}}',
        id="polygon-repeated-vertex",
    ),
    pytest.param(
        "[" * 100_000,
        id="deep-nesting-json",
    ),
]


@pytest.mark.parametrize("text", KNOWN)
def test_known_scenario_crash(tmp_path: Path, text: str) -> None:
    """A scenario that once crashed or hung the loader or the geometry is refused or run, never a crash or hang."""
    f = tmp_path / "s.json"
    f.write_text(text, encoding="utf-8")
    run_case(["simulate", str(f)], limit_s=5.0)


@pytest.mark.parametrize(
    "data",
    [
        pytest.param(
            b"length_m = \xff\n",
            id="bad-encoding",
        ),
        pytest.param(
            b"x = " + b"[" * 5000 + b"1" + b"]" * 5000 + b"\n",
            id="deep-nesting",
        ),
    ],
)
def test_known_toml_crash(tmp_path: Path, data: bytes) -> None:
    """A params file the shared TOML reader cannot decode is one line, exit 2."""
    f = tmp_path / "p.toml"
    f.write_bytes(data)
    assert run_case(["decide", "--ranges", "4,4,4,4,4,4,4,4", "--params", str(f)])[0] == 2


@pytest.mark.parametrize("word", ["\r", "a\u2028b", "x\x1cy", "\x85"], ids=["cr", "line-separator", "file-separator", "nel"])
def test_usage_error_with_a_line_break_in_a_word_is_one_line(word: str) -> None:
    """An unrecognised word holding a character that splits lines still gives a one-line error, exit 2."""
    assert run_case(["check", word])[0] == 2
