"""Where every parameter's value comes from, as data the report's assumption ledger renders.

The reasons are the ones spec/params.py gives in its docstring and field comments; each entry
says whether the value is the paper's, a reading of a damaged or silent passage, a property of
the platform, or navproof's own choice.
"""

from __future__ import annotations

from dataclasses import dataclass

PAPER_VALUE = "paper"
READING = "reading"
PLATFORM = "platform"
NAVPROOF = "navproof"
KINDS = (PAPER_VALUE, READING, PLATFORM, NAVPROOF)


@dataclass(frozen=True)
class Source:
    """The origin of one parameter value."""

    kind: str
    where: str

    def __post_init__(self) -> None:
        assert self.kind in KINDS, self.kind


#: For every Params field: where the paper's configuration takes its value from.
PARAM_SOURCES: dict[str, Source] = {
    "sensors": Source(PAPER_VALUE, "Table 1: sonar positions, heights and ray angles"),
    "length_m": Source(PAPER_VALUE, "l_1, Section 4.1"),
    "width_m": Source(PAPER_VALUE, "l_2, Section 4.1"),
    "footprint_x_offset_m": Source(
        READING,
        "footprint centred on the body origin: R = l_1/2 is the circle "
        "about that origin and Table 1's front ring sits inside half the length",
    ),
    "robot_radius_m": Source(PAPER_VALUE, 'R, Section 3.1 ("0.22 m in this paper")'),
    "security_distance_m": Source(PAPER_VALUE, "D_s, Section 4.1"),
    "threshold_m": Source(PAPER_VALUE, "R_th, Section 4.1; D_i is clipped here"),
    "dbar_m": Source(PAPER_VALUE, "D-bar, Section 4.1 (turn preference margin)"),
    "dmin_bar_m": Source(PAPER_VALUE, "d-bar_min of Eq. 15, Section 3.2"),
    "period_s": Source(PAPER_VALUE, "control loop time, Section 4.1"),
    "v_max_mps": Source(
        NAVPROOF,
        "the OCR lost v_max; 0.3 m/s, a conservative indoor P3-DX speed whose one-period travel (0.03 m) stays inside D_s; "
        "the Section 4 reproduction also runs the two readings of the lost value, 0.523 m/s and 0.5 m/s (spec.paper)",
    ),
    "omega_max_radps": Source(READING, 'the OCR\'s "v_max = 0.523 rad/s" read as omega_max (30 deg/s)'),
    "goal_tol_m": Source(NAVPROOF, 'the paper\'s "rho ~ 0" has no number; 0.05 m covers its final pose, 0.034 m from the target'),
    "range_max_m": Source(PLATFORM, "P3-DX sonar maximum range; the paper gives none"),
    "sector_width_rad": Source(PAPER_VALUE, "the three 60 degree regions of Fig. 6, Section 3.1"),
    "sector_tol_rad": Source(NAVPROOF, "Table 1 angles are rounded to 1e-3 rad, so region membership allows that much"),
    "lookahead_m": Source(NAVPROOF, "distance of the direction policy's steering point (the paper names no point)"),
    "passage_width_m": Source(
        NAVPROOF,
        'the passage test of the run-time D_s reduction (spec.dsred); 0: none. The paper reduces D_s "for a narrow '
        'passage" (line 252) with no test',
    ),
    "open_security_distance_m": Source(
        NAVPROOF,
        "D_s outside a passage when the reduction is in force (spec.dsred): the paper's 0.1 m; unused (0) otherwise",
    ),
}

#: Why navproof's configurations depart from the paper's value, per changed field.
CORRECTED_CHANGES: dict[str, str] = {
    "robot_radius_m": "raised to 0.30 m so the circle encloses the footprint's corners (half-diagonal "
    "0.2907 m > 0.22 m, see GEOM-FOOTPRINT)",
    "security_distance_m": "corrected-dsred: D_s_min = 0.01 m, the reduced D_s in a narrow passage (spec.dsred) and the "
    'value every property is held to; the paper reduces D_s "to a small value" (line 252) and gives none: 0.01 m is '
    "the largest that puts the narrowest generated doorway (0.46 m) within 2 (R + D_s_min)",
    "passage_width_m": "corrected-dsred: w = 0.64 m = 2 (R + D_s), the widest gap the paper's zone cannot pass: a "
    "reading is a passage when both side regions are nearer than w and the centre is farther than either",
    "open_security_distance_m": "corrected-dsred: the paper's D_s = 0.1 m (line 131), in force outside a passage",
}
