"""Seeds: a campaign's seed alone decides its examples, whatever modules the process has loaded."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis.internal.conjecture import providers

from proofs.fuzz import GUIDED_PER_EXAMPLE
from proofs.fuzz.campaign import Property, run_campaign
from proofs.fuzz.seeding import campaign_seed, pinned_constants
from proofs.fuzz.worlds import FuzzCase
from proofs.schema import encode
from spec.configs import CONFIGS

ROOT = Path(__file__).resolve().parents[3]

#: Prints how many examples a never-failing campaign drew and a digest of their worlds, after
#: importing the modules named on the command line (each brings its own literal constants).
_SEQUENCE = """
import hashlib, importlib, sys
for name in sys.argv[2:]:
    importlib.import_module(name)
from proofs.fuzz.campaign import Property, run_campaign
from spec.configs import CONFIGS
worlds = []
def robustness(ep, feasible, case, params):
    worlds.append(repr((case.world.obstacles, case.start, case.goal)))
    return 0.0
never = Property("SIM-NEVER", "never fails", False, lambda ep, f: False, robustness)
run_campaign(never, CONFIGS["corrected"], "ray", examples=20, seed=int(sys.argv[1]), budget_s=600, save_dir=None)
print(len(worlds), hashlib.sha256("\\n".join(worlds).encode()).hexdigest())
"""


def _sequence_here(seed: int) -> str:
    worlds: list[str] = []

    def robustness(ep: object, feasible: object, case: FuzzCase, params: object) -> float:
        worlds.append(repr((case.world.obstacles, case.start, case.goal)))
        return 0.0

    never = Property("SIM-NEVER", "never fails", False, lambda ep, f: False, robustness)
    run_campaign(never, CONFIGS["corrected"], "ray", examples=20, seed=seed, budget_s=600, save_dir=None)
    return f"{len(worlds)} {hashlib.sha256(chr(10).join(worlds).encode()).hexdigest()}"


@pytest.mark.slow
def test_same_seed_same_examples_across_processes_and_imports() -> None:
    """Two fresh processes importing different modules, and this pytest process, draw the same examples for one seed."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    imports = ([], ["proofs.smt.prove", "proofs.symbolic.blind", "proofs.report.ledger", "spec.properties"])
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _SEQUENCE, "3", *names],
            cwd=ROOT,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for names in imports
    ]
    deadline = time.monotonic() + 300.0
    outputs = []
    try:
        for p in procs:
            out, err = p.communicate(timeout=max(1.0, deadline - time.monotonic()))
            assert p.returncode == 0, err
            outputs.append(out.strip())
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
    assert outputs[0] == outputs[1] == _sequence_here(3)


def test_pinned_constants_replaces_the_hook_hypothesis_reads(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """hypothesis still mines a loaded local module's constants through _get_local_constants, and the pin empties them."""
    (tmp_path / "navproof_constant_probe.py").write_text("PROBE = 4242.4242\n", encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    __import__("navproof_constant_probe")
    monkeypatch.setattr(providers, "_sys_modules_len", None)  # its rescan is keyed on len(sys.modules) alone
    assert 4242.4242 in providers.HypothesisProvider(None)._local_constants.floats
    with pinned_constants():
        pinned = providers.HypothesisProvider(None)._local_constants
        assert len(pinned) == 0 and not providers.CONSTANTS_CACHE.cache
    assert 4242.4242 in providers._get_local_constants().floats


def test_campaign_seeds_differ_per_campaign() -> None:
    """Campaigns of one run get different hypothesis seeds, each a non-negative 63-bit integer."""
    names = [
        ("SIM-NO-COLLISION", "corrected", "ray"),
        ("SIM-NO-COLLISION", "corrected", "cone"),
        ("SIM-NO-DEADLOCK", "corrected", "ray"),
    ]
    seeds = {campaign_seed(0, *n) for n in names} | {campaign_seed(1, *names[0])}
    assert len(seeds) == 4 and all(0 <= s < 2**63 for s in seeds)


@pytest.mark.slow
def test_cli_and_api_campaigns_agree_at_a_seed(tmp_path: Path) -> None:
    """`navproof fuzz` in a fresh process and run_campaign in this one report the same search for one seed."""
    out = tmp_path / "r.json"
    argv = [
        "fuzz",
        "--only",
        "SIM-NO-COLLISION-RAY",
        "--examples",
        "8",
        "--seed",
        "4",
        "--save",
        str(tmp_path),
        "--json",
        str(out),
    ]
    proc = subprocess.run(
        [sys.executable, "-m", "proofs.cli", *argv],
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        timeout=600,
        check=False,
    )
    assert proc.returncode in (0, 1)
    [cli] = [o for o in json.loads(out.read_text(encoding="utf-8"))["obligations"] if o["id"] == "SIM-NO-COLLISION-RAY"]
    api = run_campaign(
        "SIM-NO-COLLISION",
        CONFIGS["corrected"],
        "ray",
        examples=8,
        seed=4,
        budget_s=600,
        save_dir=None,
        guided=GUIDED_PER_EXAMPLE * 8,  # as every campaign obligation runs it
    )
    assert api.details is not None
    mine = encode(api.details)
    for key in ("examples", "shrink_episodes", "outcomes", "families", "min_clearance_m"):
        assert cli["details"][key] == mine[key], key
