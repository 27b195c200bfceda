"""``navproof decide``: run the compiled supervisor on one sonar vector and print its decision."""

from __future__ import annotations

import argparse
import json
import math
from typing import TYPE_CHECKING

from proofs.cli.args import add_variant_or_controller, finite_list, float_list, params_arg
from spec.configs import CONFIGS
from spec.errors import InputError

if TYPE_CHECKING:
    from nav_impl.controller import Decision


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "decide",
        help="decide one step for raw sonar readings",
        description="Run a supervisor variant on one raw sonar vector (Table 1 order).",
    )
    add_variant_or_controller(p, choices=list(CONFIGS), default="corrected", help="configuration")
    p.add_argument("--ranges", required=True, help="raw readings d0,d1,...,d7 in metres")
    p.add_argument("--goal", help="goal X,Y in the world frame (m)")
    p.add_argument("--pose", help="robot pose X,Y,THETA (m, m, rad); default 0,0,0")
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over the variant's parameters")
    p.add_argument("--law", choices=["eq16", "arc"], help="velocity law (default: the variant's)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``decide``."""
    from nav_impl.controller import Controller
    from proofs.run.selection import select_controller

    cfg = select_controller(args.controller, args.params)[0].config if args.controller else CONFIGS[args.variant]
    params = cfg.params if args.controller else params_arg(args.params, cfg.params)
    ranges = float_list(args.ranges, "ranges", len(params.sensors))
    ctl = Controller(cfg.variant, params, law=args.law or cfg.law, policy_name=cfg.policy)
    if args.goal is None and args.pose is not None:
        raise InputError(f"pose={args.pose!r}: --pose needs --goal")
    if args.goal is not None:
        goal = finite_list(args.goal, "goal", 2)
        pose = finite_list(args.pose, "pose", 3) if args.pose else [0.0, 0.0, 0.0]
        dec = ctl.decide_pose(ranges, pose, goal)
    else:
        dec = ctl.decide(ranges)
    print(json.dumps(as_json(dec, cfg.name), allow_nan=False) if args.json else as_text(dec, cfg.name))
    return 0


def as_json(dec: Decision, variant: str) -> dict[str, object]:
    """The decision as the documented JSON object: a non-finite number (NaN for an invalid reading,
    infinity for no goal or an open sector) becomes null."""

    def num(x: float) -> float | None:
        return x if math.isfinite(x) else None

    return {
        "variant": variant,
        "state": dec.state.value,
        "leaf": dec.leaf,
        "D": [num(x) for x in dec.D],
        "DL": num(dec.DL),
        "DC": num(dec.DC),
        "DR": num(dec.DR),
        "Dmin": num(dec.Dmin),
        "invalid": list(dec.invalid),
        "rho": num(dec.rho_m),
        "xi": num(dec.xi_rad),
        "v": num(dec.v_mps),
        "omega": num(dec.omega_radps),
    }


def as_text(dec: Decision, variant: str) -> str:
    """The decision as a short human-readable block."""
    d = ", ".join(f"{x:.3f}" for x in dec.D)
    lines = [
        f"variant   {variant}",
        f"state     {dec.state.value}   (rule {dec.leaf or 'root'})",
        f"D_i       [{d}] m",
        f"D^L={dec.DL:.3f}  D^C={dec.DC:.3f}  D^R={dec.DR:.3f}  D_min={dec.Dmin:.3f} m",
        f"invalid   {', '.join(f'd{i}' for i in dec.invalid) if dec.invalid else 'none'}",
        f"goal      rho={dec.rho_m:.3f} m  xi={dec.xi_rad:.3f} rad" if math.isfinite(dec.rho_m) else "goal      none",
        f"command   v={dec.v_mps:.4f} m/s  omega={dec.omega_radps:.4f} rad/s",
    ]
    return "\n".join(lines)
