"""Every command checks its inputs before any work starts: a bad path, bound or file is one line
on stderr and exit 2, with nothing run; number lists may start negative; JSON has no 'inf'."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from proofs.cli import build_parser, main
from proofs.cli.args import MAX_JOBS

FREE = "4,4,4,4,4,4,4,4"


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    """The single stderr line of a refused command (asserting nothing ran: no stdout)."""
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and lines[0].startswith("navproof: error: "), (out, err)
    return lines[0]


def _bad_paths(tmp: Path) -> dict[str, str]:
    """Output file paths that cannot be written: a folder, a missing parent, a file as parent."""
    (tmp / "a-file").write_text("x")
    return {"folder": str(tmp), "missing": str(tmp / "no" / "x.out"), "under-file": str(tmp / "a-file" / "x.out")}


@pytest.mark.parametrize("kind", ["folder", "missing", "under-file"])
@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["prove", "--only", "EQ-3"], "--json"),
        (["prove", "--only", "EQ-3"], "--junit"),
        (["fuzz", "--only", "SIM-NO-COLLISION-RAY", "--examples", "1"], "--json"),
        (["fuzz", "--only", "SIM-NO-COLLISION-RAY", "--examples", "1"], "--junit"),
        (["simulate", "paper"], "--plot"),
    ],
)
def test_unwritable_output_file_is_refused_up_front(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str], flag: str, kind: str
) -> None:
    """An output file that is a folder or lacks a parent folder is one line naming the flag, before any work."""
    path = _bad_paths(tmp_path)[kind]
    assert main([*argv, flag, path]) == 2
    assert f"{flag.lstrip('-')}={path!r}" in _one_error_line(capsys)


def test_replay_plot_to_a_folder_is_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """replay --plot DIR is one line, not IsADirectoryError."""
    assert main(["replay", str(tmp_path / "missing.json"), "--plot", str(tmp_path)]) == 2
    assert "plot=" in _one_error_line(capsys)


@pytest.mark.parametrize(
    ("argv", "name"), [(["check", "--fast", "--out"], "out"), (["fuzz", "--examples", "1", "--save"], "save")]
)
def test_output_folder_that_is_a_file_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str], name: str
) -> None:
    """--out/--save naming an existing file (or a path under one) is one line, before any work."""
    f = tmp_path / "a-file"
    f.write_text("x")
    for path in (f, f / "sub"):
        assert main([*argv, str(path)]) == 2
        assert f"{name}={str(path)!r}" in _one_error_line(capsys)


@pytest.mark.parametrize("jobs", [0, -1, MAX_JOBS + 1, 100])
def test_jobs_out_of_bounds_is_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path, jobs: int) -> None:
    """--jobs outside 1..MAX_JOBS is one line naming jobs."""
    assert main(["check", "--fast", "--out", str(tmp_path), "--jobs", str(jobs)]) == 2
    assert f"jobs={jobs}" in _one_error_line(capsys)


def test_jobs_bound_is_in_the_help(capsys: pytest.CaptureFixture[str]) -> None:
    """check --help states the --jobs bound."""
    with pytest.raises(SystemExit):
        build_parser().parse_args(["check", "--help"])
    assert f"1 to {MAX_JOBS}" in capsys.readouterr().out


@pytest.mark.parametrize("command", [["fuzz", "--examples", "1"], ["check", "--fast"]])
def test_project_accept_file_is_read_up_front(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, command: list[str]
) -> None:
    """fuzz, like check, reads navproof-accept.toml from the current folder and refuses a bad one before work."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "navproof-accept.toml").write_text(
        'format_version = 2\n[[accept]]\nid = "SIM-NO-DEADLOCK-RAY"\nvariant = "corrected"\n'
    )
    out = ["--out", str(tmp_path / "r")] if command[0] == "check" else ["--save", str(tmp_path / "s")]
    assert main([*command, *out]) == 2
    assert "missing key" in _one_error_line(capsys)


def test_fuzz_accept_flag_is_read_up_front(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """fuzz --accept FILE is validated before any campaign runs."""
    f = tmp_path / "accept.toml"
    f.write_text("format_version = 2\naccept = 3\n")
    assert main(["fuzz", "--examples", "1", "--save", str(tmp_path / "s"), "--accept", str(f)]) == 2
    assert "accept=3" in _one_error_line(capsys)


def test_fuzz_saves_where_check_publishes() -> None:
    """fuzz's default --save is the scenarios folder of check's default --out."""
    parser = build_parser()
    assert parser.parse_args(["fuzz"]).save == str(Path(parser.parse_args(["check"]).out) / "scenarios")


@pytest.mark.parametrize("argv", [["fuzz", "--examples", "0"], ["fuzz", "--timeout", "inf"], ["prove", "--timeout", "nan"]])
def test_nonsense_budgets_are_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str]) -> None:
    """Zero examples and non-finite timeouts are one line, not a campaign error verdict."""
    assert main([*argv, "--json", str(tmp_path / "r.json")]) == 2
    _one_error_line(capsys)


@pytest.mark.parametrize("ranges", ["-1,4,4,4,4,4,4,4", "-inf,4,4,4,4,4,4,4", "-.5,4,4,4,4,4,4,4"])
def test_ranges_may_start_negative(capsys: pytest.CaptureFixture[str], ranges: str) -> None:
    """decide --ranges -1,... (a separate word, not only --ranges=...) is a value: the reading is invalid."""
    assert main(["decide", "--ranges", ranges, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["invalid"] == [0]


def test_pose_may_start_negative(capsys: pytest.CaptureFixture[str]) -> None:
    """decide --pose -1,-1,0 is a value too."""
    assert main(["decide", "--ranges", FREE, "--goal", "5,5", "--pose", "-1,-1,0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["rho"] > 0


def test_json_non_finite_distances_are_null(capsys: pytest.CaptureFixture[str]) -> None:
    """Without a goal rho is infinite, and decide --json prints null for it, as documented."""
    assert main(["decide", "--ranges", FREE, "--json"]) == 0
    text = capsys.readouterr().out
    assert json.loads(text)["rho"] is None and "inf" not in text.lower()


def test_missing_command_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    """navproof without a command is a one-line error, exit 2 (not the whole help on stderr)."""
    assert main([]) == 2
    assert "command is required" in _one_error_line(capsys)
