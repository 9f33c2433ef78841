"""ofnav: safe, fast navigation of mobile robots among moving obstacles.

The Python face of ofnav's C++ core (the ``ofnav._core`` extension): maps, global planners,
local controllers, scenarios, episodes and the evaluation harness, with NumPy arrays in and
out. There is no second implementation: ``run_episode`` gives exactly what ``ofnav run``
gives, and ``evaluate`` exactly what ``ofnav eval`` gives.

Quick start::

    import ofnav
    scenario = ofnav.load_scenario("scenarios/s2.yaml")
    episode = ofnav.run_episode(scenario, run_seed=7)
    print(episode.outcome, episode.steps, episode.trace["pose"].shape)

The user guide is docs/python.md.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, Optional, Sequence, Union

from . import _core
from ._core import (
    CellState,
    ControlResult,
    ControlStatus,
    Controller,
    DistanceField,
    EpisodeInstance,
    EpisodeOutcome,
    EpisodeResult,
    EvaluationResult,
    FormatError,
    MapGenerationFailed,
    OccupancyGrid,
    PlanResult,
    PlanStatus,
    Planner,
    PlanningMap,
    Pose2,
    ReferencePath,
    ResidualModel,
    Scenario,
    UnknownCells,
    controller_names,
    controller_parameters,
    generate_map,
    generator_parameters,
    load_map,
    load_model,
    load_scenario,
    make_controller as _make_controller,
    make_planner,
    planner_names,
    planner_parameters,
    register_controller,
    run_seed,
)
from .env import NavEnv, Reward

__all__ = [
    "CellState",
    "ControlResult",
    "ControlStatus",
    "Controller",
    "DEFAULT_CONFIG",
    "DistanceField",
    "EpisodeInstance",
    "EpisodeOutcome",
    "EpisodeResult",
    "EvaluationResult",
    "FormatError",
    "HAVE_OMPL",
    "MapGenerationFailed",
    "NavEnv",
    "OccupancyGrid",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "PlanningMap",
    "Pose2",
    "ReferencePath",
    "ResidualModel",
    "Reward",
    "Scenario",
    "UnknownCells",
    "controller_names",
    "controller_parameters",
    "default_model_path",
    "evaluate",
    "generate_map",
    "generator_parameters",
    "load_map",
    "load_model",
    "load_scenario",
    "make_controller",
    "make_planner",
    "planner_names",
    "planner_parameters",
    "register_controller",
    "run_episode",
    "run_seed",
]

__version__ = "0.1.0"

#: True when this build has the rrt-star planner (OMPL).
HAVE_OMPL: bool = _core.HAVE_OMPL

#: The configuration ``ofnav run`` runs by default: Improved A* with ofnav's controller.
DEFAULT_CONFIG = "improved-astar+ofnav-mpc"

ModelArg = Union[None, str, "os.PathLike[str]", ResidualModel]


def default_model_path() -> Path:
    """The shipped Neural-OFMPC model (models/neural_ofmpc.ofnn), installed with the package."""
    return Path(__file__).resolve().parent / "models" / "neural_ofmpc.ofnn"


def _model(model: ModelArg, needed: bool) -> Optional[ResidualModel]:
    """A loaded model: the one given (object or file), else the shipped one when `needed`."""
    if isinstance(model, ResidualModel):
        return model
    if model is not None:
        return load_model(model)
    return load_model(default_model_path()) if needed else None


def make_controller(name: str, map, *, model: ModelArg = None, **kwargs) -> Controller:
    """Builds a controller by name (controller_names()) for a robot on `map`.

    `map` is a PlanningMap or DistanceField. Keyword arguments: limits (a dict of the robot
    block's keys: v_min, v_max, omega_max, a_max, alpha_max), robot_radius_m (0.12), dt (0.05),
    seed (0), goal_tolerance_m (0.2), settings (a dict of a scenario's controller block), and the
    named controller's own parameters (controller_parameters(name)). neural-ofmpc takes `model`
    (a ResidualModel or a .ofnn file; the shipped model by default).
    """
    return _make_controller(name, map, model=_model(model, name == "neural-ofmpc"), **kwargs)


def run_episode(
    scenario: Union[Scenario, str, "os.PathLike[str]"],
    run_seed: int,
    config: str = DEFAULT_CONFIG,
    model: ModelArg = None,
    trace: bool = True,
) -> EpisodeResult:
    """Runs one episode: exactly what ``ofnav run --seed RUN_SEED --config CONFIG`` runs.

    `scenario` is a Scenario or a scenario file; `config` is "PLANNER+CONTROLLER". The result
    holds the outcome (an EpisodeOutcome), the step count, the metrics ``ofnav run`` prints and,
    with trace=True, the whole trace as NumPy arrays. Releases the GIL while it runs; Ctrl-C
    stops it (KeyboardInterrupt).
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _core._run_episode(scenario, run_seed, config,
                              _model(model, _core._needs_model(config)), trace)


def evaluate(
    scenario: Union[Scenario, str, "os.PathLike[str]"],
    configs: Union[str, Iterable[str]] = (DEFAULT_CONFIG, "astar+ofmpc", "improved-astar+ofmpc"),
    runs: int = 100,
    seed: int = 1,
    threads: int = 0,
    model: ModelArg = None,
    barn_score: bool = False,
) -> EvaluationResult:
    """Paired seeded runs of several configurations: the numbers ``ofnav eval`` prints.

    Run i of every configuration uses run seed run_seed(seed, i), so the configurations meet the
    same episodes; the results are the same for any `threads` (0: all cores). Releases the GIL;
    Ctrl-C stops it (KeyboardInterrupt).
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if not isinstance(configs, str):
        configs = list(configs)
    return _core._evaluate(scenario, configs, runs, seed, threads,
                           _model(model, _core._needs_model(configs)), barn_score)


def _to_pandas(self: EvaluationResult):
    """The records as a pandas DataFrame (pandas is optional: ImportError without it)."""
    import pandas  # noqa: PLC0415 - optional dependency

    return pandas.DataFrame(self.columns())


EvaluationResult.to_pandas = _to_pandas
