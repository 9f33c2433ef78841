"""NavEnv: a scenario as a Gymnasium-style environment.

The episode of each reset is the scenario's episode of one run seed, stepped through the same
C++ simulation ``ofnav run`` uses (sim/episode.hpp's EpisodeStepper): a step is one control
period (the scenario's dt, 0.05 s), the robot moves exactly along the arc of the command, the
obstacles move after it, and the episode ends on a collision, at the goal, or at max_steps.

Gymnasium is not a dependency (it is not in Debian 12); the API follows its conventions:
``reset(seed=None, options=None) -> (obs, info)`` and
``step(action) -> (obs, reward, terminated, truncated, info)``. The spaces are dicts
(``{"type": "Box", "shape", "dtype", "low", "high"}``, or ``{"type": "Dict", "spaces": {...}}``),
which ``gymnasium.spaces.Box(low=s["low"], high=s["high"], dtype=s["dtype"])`` takes as they are.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from . import _core

#: The names of the 15 policy features (control/features.hpp, the lookahead set), in order.
FEATURE_NAMES = (
    "stop_gap",
    "risk_flag",
    "time_to_closest_approach",
    "predicted_clearance",
    "relative_velocity_x",
    "relative_velocity_y",
    "heading_error",
    "lateral_deviation",
    "speed",
    "turn_rate",
    "goal_distance",
    "go_gap",
    "obstacle_bearing_sin",
    "obstacle_bearing_cos",
    "static_clearance",
)


@dataclass(frozen=True)
class Reward:
    """The reward of one step: the sum of

    - ``progress`` x the arc length [m] the robot advanced along the reference path this step
      (never negative: progress along the path does not run backwards);
    - ``time`` every step (a cost when negative);
    - ``success`` on the step that reaches the goal;
    - ``collision`` on the step that hits a wall or an obstacle;
    - ``timeout`` on the step that reaches max_steps (the episode is truncated).
    """

    progress: float = 1.0
    time: float = -0.01
    success: float = 10.0
    collision: float = -10.0
    timeout: float = 0.0


def box(low, high, dtype) -> Dict[str, Any]:
    """A Box space in the dict form: {"type": "Box", "shape", "dtype", "low", "high"}."""
    low = np.asarray(low, dtype=dtype)
    high = np.asarray(high, dtype=dtype)
    return {"type": "Box", "shape": low.shape, "dtype": np.dtype(dtype), "low": low, "high": high}


def contains(space: Dict[str, Any], value) -> bool:
    """True when `value` lies in `space` (a Box or Dict space in the dict form)."""
    if space["type"] == "Dict":
        return (isinstance(value, dict) and set(value) == set(space["spaces"])
                and all(contains(s, value[k]) for k, s in space["spaces"].items()))
    value = np.asarray(value)
    return (value.shape == tuple(space["shape"]) and value.dtype == space["dtype"]
            and bool(np.all(value >= space["low"])) and bool(np.all(value <= space["high"])))


class NavEnv:
    """A scenario as an environment: one episode of a run seed per reset().

    Parameters
    ----------
    scenario:
        A Scenario or a scenario file.
    run_seed:
        When given, every reset() runs this run seed's episode, unless reset(seed=...) or
        options={"run_seed": ...} ask otherwise. When None, the k-th reset after reset(seed=s)
        runs run_seed(s, k), the same episodes as ``ofnav eval --seed s`` (s = 1 until a seed is
        given).
    controller_base:
        None: the action is the command (v [m/s], omega [rad/s]). "ofmpc": the action is the
        residual (beta_v, delta_omega) on OFMPC's command, as Neural-OFMPC applies it (eq. 9-12,
        without the shield): v = clamp(beta_v v_of), omega = clamp(omega_of + delta_omega).
        Either way the robot's limits (eq. 8) then apply.
    planner:
        The global planner of the reference path (a planner_names() name).
    observation:
        "features": the 15 policy features (float32, each in [-1, 1]). "raw": a dict of the
        features and the raw state: pose (x, y, yaw), previous command (v, omega), goal (x, y),
        base_command (OFMPC's (v, omega)), and the perceived obstacles as an (M, 5) array x, y,
        vx, vy, radius with an (M,) present mask.
    reward:
        A Reward (its defaults otherwise).
    """

    metadata: Dict[str, Any] = {"render_modes": []}
    render_mode = None

    def __init__(
        self,
        scenario: Union["_core.Scenario", str, "os.PathLike[str]"],
        run_seed: Optional[int] = None,
        controller_base: Optional[str] = None,
        planner: str = "improved-astar",
        observation: str = "features",
        reward: Optional[Reward] = None,
    ) -> None:
        if not isinstance(scenario, _core.Scenario):
            scenario = _core.load_scenario(scenario)
        if controller_base not in (None, "ofmpc"):
            raise ValueError(f"controller_base: expected None or 'ofmpc', got {controller_base!r}")
        if observation not in ("features", "raw"):
            raise ValueError(f"observation: expected 'features' or 'raw', got {observation!r}")
        if planner not in _core.planner_names():
            raise ValueError(f"planner: unknown planner {planner!r} (known: "
                             f"{', '.join(_core.planner_names())})")
        self.scenario = scenario
        self.controller_base = controller_base
        self.planner = planner
        self.observation = observation
        self.reward = reward if reward is not None else Reward()
        self._fixed_run_seed = run_seed
        self._base_seed = 1
        self._episode = 0
        self._session: Optional[_core._EpisodeSession] = None
        limits = scenario.limits
        features = box(-np.ones(15), np.ones(15), np.float32)
        if observation == "features":
            self.observation_space = features
        else:
            big = np.finfo(np.float64).max
            self.observation_space = {"type": "Dict", "spaces": {
                "features": features,
                "pose": box([-big, -big, -big], [big, big, big], np.float64),
                "previous": box([limits["v_min"], -limits["omega_max"]],
                                [limits["v_max"], limits["omega_max"]], np.float64),
                "goal": box([-big, -big], [big, big], np.float64),
                "base_command": box([limits["v_min"], -limits["omega_max"]],
                                    [limits["v_max"], limits["omega_max"]], np.float64),
            }}
            # The obstacle array's row count is the scenario's: not part of the Box spaces.
        if controller_base is None:
            self.action_space = box([limits["v_min"], -limits["omega_max"]],
                                    [limits["v_max"], limits["omega_max"]], np.float64)
        else:
            self.action_space = box([0.0, -limits["omega_max"]], [2.0, limits["omega_max"]],
                                    np.float64)

    # -- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Any, Dict[str, Any]]:
        """Starts an episode; returns (observation, info). Raises RuntimeError when the
        episode's path cannot be planned (info of a failed plan would have no observation)."""
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"options: expected a dict or None, got {options!r}")
        unknown = set(options or {}) - {"run_seed"}
        if unknown:
            raise ValueError(f"options: unknown key(s) {sorted(unknown)} (allowed: run_seed)")
        if seed is not None:
            self._base_seed = int(seed)
            self._episode = 0
            self._fixed_run_seed = None
        if options and "run_seed" in options:
            rs = int(options["run_seed"])
        elif self._fixed_run_seed is not None:
            rs = self._fixed_run_seed
        else:
            rs = _core.run_seed(self._base_seed, self._episode)
            self._episode += 1
        session = _core._EpisodeSession(self.scenario, rs, self.planner)
        if not session.planned:
            self._session = None
            raise RuntimeError(f"scenario '{self.scenario.name}', run seed {rs}: no path was "
                               f"planned ({self.planner})")
        self._session = session
        raw = session.observe()
        return self._observation(raw), self._info(raw)

    def step(self, action) -> Tuple[Any, float, bool, bool, Dict[str, Any]]:
        """Applies one action for one control period; returns (observation, reward,
        terminated, truncated, info). terminated: the goal was reached or the robot collided;
        truncated: max_steps was reached first. The observation after the last step is the last
        one seen (there is no next state to perceive)."""
        s = self._session
        if s is None or not s.running:
            raise RuntimeError("step: the episode has ended (or never began); call reset()")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,):
            raise ValueError(f"action: expected shape (2,), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action: every value must be finite, got {a.tolist()}")
        before = s.progress
        if self.controller_base is None:
            applied = s.step_command(float(a[0]), float(a[1]))
        else:
            applied = s.step_residual(float(a[0]), float(a[1]))
        outcome = s.outcome
        r = self.reward
        reward = r.progress * (s.progress - before) + r.time
        terminated = not s.running and outcome != _core.EpisodeOutcome.TIMEOUT
        truncated = not s.running and outcome == _core.EpisodeOutcome.TIMEOUT
        if outcome == _core.EpisodeOutcome.SUCCESS:
            reward += r.success
        elif outcome in (_core.EpisodeOutcome.COLLISION_STATIC,
                         _core.EpisodeOutcome.COLLISION_DYNAMIC):
            reward += r.collision
        elif truncated:
            reward += r.timeout
        if s.running:
            self._last = s.observe()
        info = self._info(self._last)
        info["applied"] = applied
        return self._observation(self._last), float(reward), terminated, truncated, info

    def close(self) -> None:
        self._session = None

    def __repr__(self) -> str:
        return (f"NavEnv('{self.scenario.name}', controller_base={self.controller_base!r}, "
                f"planner={self.planner!r}, observation={self.observation!r}, "
                f"run_seed={self.run_seed})")

    # -- helpers ----------------------------------------------------------------------------
    @property
    def run_seed(self) -> Optional[int]:
        """The run seed of the current episode (None before the first reset)."""
        return None if self._session is None else self._session.run_seed

    def _observation(self, raw):
        self._last = raw
        if self.observation == "features":
            return raw["features"].copy()
        return {
            "features": raw["features"].copy(),
            "pose": np.array(raw["pose"]),
            "previous": np.array(raw["previous"]),
            "goal": np.array(self._session.goal),
            "base_command": np.array(raw["base_command"]),
            "obstacles": raw["obstacles"],
            "present": raw["present"],
        }

    def _info(self, raw) -> Dict[str, Any]:
        s = self._session
        running = s.running
        return {
            "run_seed": s.run_seed,
            "step": s.steps,
            "outcome": None if running else s.outcome,
            "progress_m": s.progress,
            "path_length_m": s.path_length,
            "base_command": raw["base_command"],
        }
