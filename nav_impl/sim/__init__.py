"""The kinematic simulator: a world of obstacles, sonar models, exact arc motion of Eq. 2, a swept
collision check and closed-loop episodes through the compiled supervisor, plus scenario files."""

from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import OUTCOMES, Episode, closed_loop_step, run_episode
from nav_impl.sim.scenario import Scenario, load_scenario, loads_scenario, scenario_from_dict, shipped_scenario
from nav_impl.sim.sonar import SONAR_MODELS, SonarModel, sonar_model
from nav_impl.sim.world import Circle, Polygon, Segment, World, box

__all__ = [
    "OUTCOMES",
    "SONAR_MODELS",
    "Circle",
    "Episode",
    "Limits",
    "Polygon",
    "Scenario",
    "Segment",
    "SonarModel",
    "World",
    "box",
    "closed_loop_step",
    "load_scenario",
    "loads_scenario",
    "run_episode",
    "scenario_from_dict",
    "shipped_scenario",
    "sonar_model",
]
