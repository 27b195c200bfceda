"""Fig. 7-like plots of an episode: the path with sonar points, the heading, and v and omega."""

from __future__ import annotations

import numpy as np

from nav_impl.sim.collision import Footprint
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import wrap
from nav_impl.sim.scenario import Scenario
from nav_impl.sim.sonar import echo_points
from nav_impl.sim.world import Circle, Polygon, Segment, World
from proofs.render.svg import Axes, figure

_MAX_ECHOES = 1500


def world_axes(world: World, *, title: str = "", width_px: int = 640, height_px: int = 460) -> Axes:
    """An equal-aspect panel with every obstacle drawn (x and y in metres)."""
    ax = Axes(title=title, xlabel="X [m]", ylabel="Y [m]", width_px=width_px, height_px=height_px, equal_aspect=True)
    for ob in world.obstacles:
        if isinstance(ob, Circle):
            ax.circle(ob.x_m, ob.y_m, ob.radius_m)
        elif isinstance(ob, Polygon):
            ax.polygon(ob.vertices_m)
        elif isinstance(ob, Segment):
            ax.segment(ob.ax_m, ob.ay_m, ob.bx_m, ob.by_m)
    return ax


def episode_figure(scenario: Scenario, episode: Episode, title: str = "") -> str:
    """(a) the path with the sonar points the robot saw, start, goal and end footprint; (b) the
    heading; (c) v and omega over time, as one SVG document."""
    world = world_axes(
        scenario.world, title=title or f"{scenario.name or 'scenario'}: {episode.outcome} at t = {episode.time_s:.1f} s"
    )
    p = episode.poses
    n = episode.ticks
    if n:
        every = max(1, int(np.ceil(n * len(scenario.params.sensors) / _MAX_ECHOES)))
        pts = echo_points(p[:n:every], episode.readings[::every], scenario.params).reshape(-1, 2)
        world.scatter(pts[:, 0], pts[:, 1], color="#9467bd", size_px=1.3, label="sonar points")
    world.line(p[:, 0], p[:, 1], color="#1f77b4", width=1.8, label="path")
    corners = Footprint.of(scenario.params).corners_world(tuple(p[-1]))
    world.polygon([tuple(c) for c in corners], fill="none", stroke="#1f77b4", width=1.2)
    world.marker(scenario.start[0], scenario.start[1], shape="circle", color="#2ca02c", label="start")
    world.marker(scenario.goal[0], scenario.goal[1], shape="star", color="#ffbf00", size_px=8, label="goal")
    if episode.contact is not None:
        world.marker(episode.contact.pose[0], episode.contact.pose[1], shape="cross", color="#d62728", label="collision")
    t = episode.times_s
    heading = Axes(title="heading", xlabel="t [s]", ylabel="theta [rad]", width_px=640, height_px=200, legend=False)
    heading.line(t, [wrap(float(th)) for th in p[:, 2]], color="#1f77b4")
    vel = Axes(title="velocities", xlabel="t [s]", ylabel="v [m/s], omega [rad/s]", width_px=640, height_px=220)
    if n:
        tc = list(t[: n + 1]) if len(t) > n else list(t[:n])
        cmd_v = [*episode.commands[:, 0], episode.commands[-1, 0]][: len(tc)]
        cmd_w = [*episode.commands[:, 1], episode.commands[-1, 1]][: len(tc)]
        vel.line(tc, cmd_v, color="#1f77b4", label="v", step=True)
        vel.line(tc, cmd_w, color="#d62728", label="omega", step=True)
    vel.hline(0.0)
    return figure([world, heading, vel], columns=1)
