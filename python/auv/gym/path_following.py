"""Path following on the actuated REMUS 100: :class:`PathFollowEnv` and its vector form.

The vehicle of a line-of-sight scenario (``[controller] kind = "line-of-sight"``, e.g. the
built-in ``remus100-waypoints-ilos``) follows the scenario's ``[mission]`` path in the
scenario's current, commanding its propeller and fins directly. Each step holds the action for
``dt`` seconds and integrates the 6-DOF model with the scenario's RK45 tolerances in Rust
(``auv._auv.PathTask``); the path follower's virtual target and laws move with the vehicle, so
the observation is the one the mission's guidance acts on.

Action (``Box(-1, 1, (5,))``)
    ``[n_c / n_max, δ₁ / δ_max, …, δ₄ / δ_max]``: the shaft-speed command and the fin-angle
    commands (upper rudder, lower rudder, port and starboard stern plane; Prestero's signs) as
    fractions of their limits; values outside ``[-1, 1]`` are clipped. The actuators follow the
    commands with their lags and rate limits.
Observation (``Box(-inf, inf, (15,))``, float32)
    ``OBSERVATION_NAMES``: the cross- and vertical-track errors (m), the heading and pitch
    errors to the LOS guidance's desired angles (rad), the body velocity ``ν`` (m/s, rad/s),
    the shaft speed (rev/s) and the four fin angles (rad); with ``obs_noise``, plus Gaussian
    noise of those standard deviations.
Reward
    ``Δs − λ (e_y² + e_z²) dt`` per step: the metres the virtual target advanced along the path,
    less ``λ = 0.05`` per square metre and second of track error.
Termination
    at the end of the path (``info["reason"] = "done"``, ``info["is_success"] = True``); when a
    track error leaves the corridor (``"corridor"``); when the model fails (``"singularity"``
    at the Euler angles' gimbal lock, ``"seabed"`` on reaching a ``[seabed]``; the exception is
    ``info["error"]``). Truncation at ``max_time`` (default 1.5 times the path's length over
    the cruise speed).
Reset
    from the scenario's initial pose moved ``U(-start_offset, start_offset)`` metres to the side
    and turned ``U(-heading_noise, heading_noise)`` degrees, both drawn from the environment's
    seeded generator, at the cruise speed. ``options={"q0": [...]}`` gives the pose.

Seeded runs are bit for bit reproducible, and :class:`PathFollowVectorEnv` steps ``num_envs``
vehicles in one Rust call, equal step for step to as many :class:`PathFollowEnv` seeded alike.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv

from auv import _auv
from auv.simulation import Scenario, _as_scenario

__all__ = ["OBSERVATION_NAMES", "BaselinePolicy", "PathFollowEnv", "PathFollowVectorEnv"]

OBSERVATION_NAMES = (
    "cross_track",
    "vertical_track",
    "heading_error",
    "pitch_error",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "shaft_speed",
    "upper_rudder",
    "lower_rudder",
    "port_stern_plane",
    "starboard_stern_plane",
)
TRACK_PENALTY = 0.05
"""``λ`` of the reward (per m² s)."""


def _scenario(scenario: str | Scenario | dict[str, Any]) -> Scenario:
    """A scenario given as itself, a dict, a TOML file or the name of a built-in."""
    if isinstance(scenario, str) and not scenario.endswith(".toml"):
        return Scenario.builtin(scenario)
    return _as_scenario(scenario)


class _Fleet:
    """``n`` vehicles of one task: their states, legs and times, stepped together."""

    def __init__(
        self,
        scenario: str | Scenario | dict[str, Any],
        n: int,
        dt: float,
        max_time: float | None,
        corridor: float,
        start_offset: float,
        heading_noise: float,
        obs_noise: npt.ArrayLike | None,
    ) -> None:
        self.task = _auv.PathTask(_scenario(scenario))
        for name, value in [("dt", dt), ("corridor", corridor)]:
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        for name, value in [("start_offset", start_offset), ("heading_noise", heading_noise)]:
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be finite and >= 0, got {value}")
        self.n, self.dt, self.corridor = n, float(dt), float(corridor)
        self.start_offset, self.heading_noise = float(start_offset), float(heading_noise)
        self.max_time = (
            1.5 * self.task.path_length / self.task.speed if max_time is None else float(max_time)
        )
        if not (np.isfinite(self.max_time) and self.max_time > 0):
            raise ValueError(f"max_time must be positive and finite, got {max_time}")
        noise = np.zeros(len(OBSERVATION_NAMES)) if obs_noise is None else obs_noise
        self.noise = np.broadcast_to(np.asarray(noise, dtype=float), (len(OBSERVATION_NAMES),))
        if not np.all(np.isfinite(self.noise) & (self.noise >= 0)):
            raise ValueError("obs_noise must be finite and >= 0")
        shaft, fin = self.task.limits
        self.scale = np.array([shaft, fin, fin, fin, fin])
        self.states = np.zeros((n, 20))
        self.legs = np.zeros(n, dtype=np.int64)
        self.t = np.zeros(n)
        # The task's observation rows of the current states (see `_auv.PathTask.observe`).
        self.raw = np.zeros((n, 8))

    def reset_one(self, i: int, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        if options is not None and "q0" in options:
            q0 = np.asarray(options["q0"], dtype=float)
        else:
            q0 = np.array(self.task.q0, dtype=float)
            side = rng.uniform(-self.start_offset, self.start_offset)
            turn = np.radians(rng.uniform(-self.heading_noise, self.heading_noise))
            psi = q0[5]
            q0[0] -= side * np.sin(psi)
            q0[1] += side * np.cos(psi)
            q0[5] = psi + turn
        state, leg = self.task.initial_state(q0)
        self.states[i], self.legs[i], self.t[i] = state, leg, 0.0
        self.raw[i] = self.task.observe(state[np.newaxis], [leg])[0]

    def observe(self, rngs: list[np.random.Generator]) -> np.ndarray:
        o = self.raw
        obs = np.concatenate([o[:, 1:5], self.states[:, 6:17]], axis=1)
        if np.any(self.noise > 0):
            obs = obs + np.stack([rng.normal(0.0, self.noise) for rng in rngs])
        return obs.astype(np.float32)

    def commands(self, actions: npt.ArrayLike) -> np.ndarray:
        a = np.asarray(actions, dtype=float).reshape(self.n, 5)
        if not np.all(np.isfinite(a)):
            raise ValueError("actions must be finite")
        return np.clip(a, -1.0, 1.0) * self.scale

    def step(
        self, actions: npt.ArrayLike
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """Rewards, terminations, truncations and infos of one step of every vehicle."""
        before = self.raw
        states, legs, errors = self.task.step(
            self.states, self.legs, self.commands(actions), self.dt
        )
        self.states, self.legs = np.array(states), np.array(legs)
        self.t = self.t + self.dt
        after = self.raw = self.task.observe(self.states, self.legs)
        progress = after[:, 5] - before[:, 5]
        penalty = TRACK_PENALTY * (after[:, 1] ** 2 + after[:, 2] ** 2) * self.dt
        rewards = progress - penalty
        terminated = np.zeros(self.n, dtype=bool)
        infos: list[dict[str, Any]] = []
        for i in range(self.n):
            info: dict[str, Any] = {"t": self.t[i], "s": after[i, 5], "leg": int(self.legs[i])}
            if errors[i] is not None:
                info["error"] = errors[i]
                info["reason"] = (
                    "seabed" if getattr(errors[i], "quantity", "") == "altitude" else "singularity"
                )
                rewards[i] = 0.0
            elif after[i, 5] >= self.task.path_length:
                info["reason"] = "done"
                info["is_success"] = True
            elif max(abs(after[i, 1]), abs(after[i, 2])) > self.corridor:
                info["reason"] = "corridor"
            terminated[i] = "reason" in info
            infos.append(info)
        truncated = ~terminated & (self.t >= self.max_time - 1e-9)
        return rewards, terminated, truncated, infos

    def baseline(self) -> np.ndarray:
        return np.clip(self.task.baseline(self.states, self.legs) / self.scale, -1.0, 1.0)


def _spaces(n: int | None = None) -> tuple[spaces.Box, spaces.Box]:
    shape = (len(OBSERVATION_NAMES),) if n is None else (n, len(OBSERVATION_NAMES))
    action = (5,) if n is None else (n, 5)
    return (
        spaces.Box(-np.inf, np.inf, shape, dtype=np.float32),
        spaces.Box(-1.0, 1.0, action, dtype=np.float32),
    )


class PathFollowEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """The actuated REMUS 100 following a mission path (see the module documentation).

    Parameters
    ----------
    scenario : str, Scenario or dict, optional
        A line-of-sight scenario (default the built-in ``remus100-waypoints-ilos``).
    dt : float, optional
        Seconds per step (default 0.1).
    max_time : float, optional
        Truncation time (s); default 1.5 times the path's length over the cruise speed.
    corridor : float, optional
        Largest cross- or vertical-track error (m) before termination (default 25).
    start_offset : float, optional
        Largest sideways offset of the start (m, default 10).
    heading_noise : float, optional
        Largest heading offset of the start (degrees, default 20).
    obs_noise : float or array_like of shape (15,), optional
        Standard deviations of Gaussian noise on the observation (default none).

    Raises
    ------
    auv.ScenarioError
        For a scenario without ``[controller] kind = "line-of-sight"``.
    ValueError
        Naming the argument, for a non-positive ``dt``, ``max_time`` or ``corridor``.
    """

    metadata = {"render_modes": []}  # noqa: RUF012

    def __init__(
        self,
        scenario: str | Scenario | dict[str, Any] = "remus100-waypoints-ilos",
        dt: float = 0.1,
        max_time: float | None = None,
        corridor: float = 25.0,
        start_offset: float = 10.0,
        heading_noise: float = 20.0,
        obs_noise: npt.ArrayLike | None = None,
    ) -> None:
        self._fleet = _Fleet(
            scenario, 1, dt, max_time, corridor, start_offset, heading_noise, obs_noise
        )
        self.observation_space, self.action_space = _spaces()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._fleet.reset_one(0, self.np_random, options)
        obs = self._fleet.observe([self.np_random])[0]
        return obs, {"t": 0.0, "leg": int(self._fleet.legs[0])}

    def step(self, action: npt.ArrayLike) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        rewards, terminated, truncated, infos = self._fleet.step(action)
        obs = self._fleet.observe([self.np_random])[0]
        return obs, float(rewards[0]), bool(terminated[0]), bool(truncated[0]), infos[0]

    @property
    def state(self) -> np.ndarray:
        """The full state ``[η; ν; n; δ₁ … δ₄; s, ξ_h, ξ_v]`` (a copy)."""
        return self._fleet.states[0].copy()

    def baseline_action(self) -> np.ndarray:
        """The mission's guidance, velocity loop and allocation at the current state."""
        return self._fleet.baseline()[0].astype(np.float32)


def _generators(seed: int | list[int], n: int) -> list[np.random.Generator]:
    """The generators of ``n`` sub-environments: seeded ``seed + i``, or the ``i``-th seed."""
    seeds = [seed + i for i in range(n)] if isinstance(seed, int) else list(seed)
    if len(seeds) != n:
        raise ValueError(f"seed: {len(seeds)} seeds for {n} environments")
    return [seeding.np_random(s)[0] for s in seeds]


class PathFollowVectorEnv(VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """``num_envs`` :class:`PathFollowEnv` vehicles stepped in one Rust call.

    Takes :class:`PathFollowEnv`'s parameters after ``num_envs``. Sub-environment ``i`` draws
    from its own generator, seeded with ``seed + i`` (or the ``i``-th of a list of seeds), so
    it equals a :class:`PathFollowEnv` reset with that seed. Episodes restart in the step after
    they end (Gymnasium's ``AutoresetMode.NEXT_STEP``): that step ignores the vehicle's action
    and returns its first observation, a zero reward and no termination.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}  # noqa: RUF012

    def __init__(
        self,
        num_envs: int,
        scenario: str | Scenario | dict[str, Any] = "remus100-waypoints-ilos",
        dt: float = 0.1,
        max_time: float | None = None,
        corridor: float = 25.0,
        start_offset: float = 10.0,
        heading_noise: float = 20.0,
        obs_noise: npt.ArrayLike | None = None,
    ) -> None:
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        self.num_envs = int(num_envs)
        self._fleet = _Fleet(
            scenario, self.num_envs, dt, max_time, corridor, start_offset, heading_noise, obs_noise
        )
        self.single_observation_space, self.single_action_space = _spaces()
        self.observation_space, self.action_space = _spaces(self.num_envs)
        self._rngs = [seeding.np_random()[0] for _ in range(self.num_envs)]
        self._done = np.zeros(self.num_envs, dtype=bool)

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is not None:
            self._rngs = _generators(seed, self.num_envs)
        for i in range(self.num_envs):
            self._fleet.reset_one(i, self._rngs[i], options)
        self._done[:] = False
        return self._fleet.observe(self._rngs), {"t": self._fleet.t.copy()}

    def step(
        self, actions: npt.ArrayLike
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        f = self._fleet
        restart = self._done.copy()
        rewards, terminated, truncated, infos = f.step(actions)
        for i in np.flatnonzero(restart):
            f.reset_one(i, self._rngs[i], None)
        rewards[restart] = 0.0
        terminated[restart] = False
        truncated[restart] = False
        self._done = terminated | truncated
        obs = f.observe(self._rngs)
        info: dict[str, Any] = {
            "t": f.t.copy(),
            "s": np.array([d["s"] for d in infos]),
            "leg": f.legs.copy(),
        }
        reasons = np.array([d.get("reason", "") for d in infos], dtype=object)
        reasons[restart] = ""
        if np.any(reasons != ""):
            info["reason"] = reasons
            info["_reason"] = reasons != ""
        return obs, rewards, terminated, truncated, info

    def baseline_actions(self) -> np.ndarray:
        """The mission's guidance, velocity loop and allocation at each current state."""
        return self._fleet.baseline().astype(np.float32)


class BaselinePolicy:
    """The scenario's own controller as a policy: the score a learned policy is compared with.

    It reads the environment's full state (a privileged policy): ``policy(obs)`` returns the
    action the scenario's closed loop would command now. For :class:`PathFollowEnv` (shape (5,))
    and :class:`PathFollowVectorEnv` (shape (n, 5)), the mission's line-of-sight guidance,
    velocity loop and allocation; for :class:`auv.gym.TrackEnv` and
    :class:`auv.gym.TrackVectorEnv`, the scenario's static chapter-4 law (approximate
    linearization or the time-varying point stabilizer).
    """

    def __init__(self, env: gymnasium.Env[Any, Any] | VectorEnv[Any, Any, Any]) -> None:
        self.env = env.unwrapped if isinstance(env, gymnasium.Env) else env

    def __call__(self, obs: npt.ArrayLike) -> np.ndarray:
        actions = getattr(self.env, "baseline_actions", None)
        if actions is not None:
            return actions()
        action = getattr(self.env, "baseline_action", None)
        if action is None:
            raise TypeError(f"BaselinePolicy needs an auv.gym environment, got {self.env!r}")
        return action()
