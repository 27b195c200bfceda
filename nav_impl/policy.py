"""The direction policy: which point (x_k, y_k) each state steers toward (an assumption).

The paper never says which point a state drives toward, nor how the goal bearing xi enters;
navproof's default (listed in the report's assumption ledger) is:

- Forward steers toward the goal bearing xi clamped to the centre sector [-w/2, w/2];
- TurnLeft / TurnRight steer toward the bisector of the left / right sector (+-w);
- Backward steers straight back;
- Pause and NoRule stop: (v, omega) = (0, 0) (NoRule is the fail-safe of a missing rule);

each at ``lookahead_m`` (Forward: no further than the goal), with w the sector width. The
velocity law turns the point into (v, omega), scaled by mu(D_min) of Eq. 15.

The ``paper`` policy differs only in the turns: it steers at bearing +-pi/4, whose arrival
heading phi_d (Eq. 14) is +-pi/2, the value the paper's text names pure rotation; with Eq. 16 a
bisector point (bearing +-w) would get phi_d = +-2w > pi/2 and be driven backward, against the
paper's "only the forward zone was considered, hence phi_d in [-pi/2, pi/2]".

The policies are data (``spec.pipeline.STEERING``) and run as part of the compiled pipeline; this
module only documents them (the report's assumption ledger prints this text). The hand-written
reference the generated code is tested against is tests/nav_impl/reference.py.
"""
