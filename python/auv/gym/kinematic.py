"""The book's kinematic vehicle: :class:`TrackEnv`, tracking a reference or stabilizing, and
:class:`TrackVectorEnv`, many of them stepped in one Rust call.

The vehicle of a kinematic scenario (``[model] kind = "kinematic"``, e.g. ``book-4.3`` or
``book-4.5-point-stabilization``) moves by ``q̇ = G(q) v`` (eqs. 3.6-3.13) under the action,
held for ``dt`` seconds and integrated in Rust (``auv._auv.KinematicTask``). The task is the
scenario's: track its ``[reference]``, or, without one, stabilize at the origin (§4.5).

Action (``Box(-1, 1, (4,))``)
    the body inputs ``v = [v_x, ω_x, ω_y, ω_z]`` (``inputs="body"``) or the chained inputs
    ``u`` (``inputs="chained"``, held in chained coordinates), as fractions of
    ``action_limit``; clipped to ``[-1, 1]``.
Observation (``Box(-inf, inf, (11,))``, float32)
    the error ``q − q_d`` (m, rad; angles wrapped; ``q`` itself when stabilizing), the
    reference's body inputs ``v_d`` (zeros when stabilizing) and the time ``t``; with
    ``obs_noise``, plus Gaussian noise.
Reward
    ``−(‖p − p_d‖² + 0.1 ‖angles − angles_d‖²) dt``.
Termination
    the position error beyond ``box`` (``info["reason"] = "box"``); a singularity
    (``"singularity"``: the gimbal lock, and with chained inputs ``cos ψ cos θ = 0``) or a
    state outside the chained form's domain ``|ψ| < π/2`` (``"domain"``), the typed exception
    in ``info["error"]``. Truncation at the scenario's end time.
Reset
    the scenario's initial configuration plus ``U(-start_noise, start_noise)`` on each
    component (m, rad), from the seeded generator; ``options={"q0": [...]}`` sets it.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from auv import _auv
from auv.gym.path_following import _generators, _scenario
from auv.simulation import Scenario

__all__ = ["TrackEnv", "TrackVectorEnv"]


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def _error(task: Any, q: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    """``q − q_d`` (angles wrapped) and ``v_d`` at ``t``."""
    q_d, v_d = task.reference(t)
    e = q - np.asarray(q_d)
    e[3:] = _wrap(e[3:])
    return e, np.asarray(v_d)


def _observation(
    task: Any, q: np.ndarray, t: float, noise: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    e, v_d = _error(task, q, t)
    obs = np.concatenate([e, v_d, [t]])
    if np.any(noise > 0):
        obs = obs + rng.normal(0.0, noise)
    return obs.astype(np.float32)


def _outcome(
    env: TrackEnv, q: np.ndarray, t: float, error: BaseException | None
) -> tuple[float, dict[str, Any]]:
    """The reward of arriving at ``(t, q)`` and the info (``reason`` when the episode ends)."""
    info: dict[str, Any] = {}
    if error is not None:
        kind = "singularity" if isinstance(error, _auv.SingularityError) else "domain"
        info["error"], info["reason"] = error, kind
    e, _ = _error(env._task, q, t)
    reward = -(e[:3] @ e[:3] + 0.1 * (e[3:] @ e[3:])) * env.dt
    if "reason" not in info and np.linalg.norm(e[:3]) > env.box:
        info["reason"] = "box"
    info["t"] = t
    return float(reward), info


class TrackEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """The kinematic vehicle on a scenario's task (see the module documentation).

    Parameters
    ----------
    scenario : str, Scenario or dict, optional
        A kinematic scenario (default ``book-4.3-approximate-linearization``).
    inputs : {"body", "chained"}, optional
        What the actions are (default ``"body"``).
    dt : float, optional
        Seconds per step (default 0.01, the book's output step).
    action_limit : float, optional
        The input that action 1 stands for (default 20: the §4.3 law on the book's sinusoid
        asks for up to 9.9 rad/s of yaw rate).
    box : float, optional
        Largest position error (m) before termination (default 10).
    start_noise : float, optional
        Largest offset of each initial component (m, rad; default 0.1).
    obs_noise : float or array_like of shape (11,), optional
        Standard deviations of Gaussian noise on the observation (default none).

    Raises
    ------
    auv.ScenarioError
        For a scenario whose model is not kinematic.
    ValueError
        Naming the argument, for bad ``inputs``, ``dt``, ``action_limit``, ``box`` or noise.
    """

    metadata = {"render_modes": []}  # noqa: RUF012

    def __init__(
        self,
        scenario: str | Scenario | dict[str, Any] = "book-4.3-approximate-linearization",
        inputs: str = "body",
        dt: float = 0.01,
        action_limit: float = 20.0,
        box: float = 10.0,
        start_noise: float = 0.1,
        obs_noise: npt.ArrayLike | None = None,
    ) -> None:
        self._task = _auv.KinematicTask(_scenario(scenario), inputs)
        for name, value in [("dt", dt), ("action_limit", action_limit), ("box", box)]:
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        if not (np.isfinite(start_noise) and start_noise >= 0):
            raise ValueError(f"start_noise must be finite and >= 0, got {start_noise}")
        noise = 0.0 if obs_noise is None else obs_noise
        self._noise = np.broadcast_to(np.asarray(noise, dtype=float), (11,))
        if not np.all(np.isfinite(self._noise) & (self._noise >= 0)):
            raise ValueError("obs_noise must be finite and >= 0")
        self.dt, self.action_limit, self.box = float(dt), float(action_limit), float(box)
        self.start_noise = float(start_noise)
        self.observation_space = spaces.Box(-np.inf, np.inf, (11,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (4,), dtype=np.float32)
        self.t0, self.tf = self._task.t_span
        self._q = np.array(self._task.q0, dtype=float)
        self._t = self.t0

    def _obs(self) -> np.ndarray:
        return _observation(self._task, self._q, self._t, self._noise, self.np_random)

    def _start(self, rng: np.random.Generator, options: dict[str, Any] | None) -> np.ndarray:
        if options is not None and "q0" in options:
            return np.asarray(options["q0"], dtype=float).copy()
        noise = rng.uniform(-self.start_noise, self.start_noise, 6)
        return np.asarray(self._task.q0, dtype=float) + noise

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._q = self._start(self.np_random, options)
        self._t = self.t0
        return self._obs(), {"t": self._t}

    def step(self, action: npt.ArrayLike) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = np.asarray(action, dtype=float).reshape(1, 4)
        if not np.all(np.isfinite(a)):
            raise ValueError("action must be finite")
        q, errors = self._task.step(
            self._q[np.newaxis], np.clip(a, -1.0, 1.0) * self.action_limit, self.dt
        )
        self._q = np.array(q[0])
        self._t += self.dt
        reward, info = _outcome(self, self._q, self._t, errors[0])
        truncated = "reason" not in info and self._t >= self.tf - 1e-9
        return self._obs(), reward, "reason" in info, bool(truncated), info

    @property
    def state(self) -> np.ndarray:
        """The configuration ``q`` (a copy)."""
        return self._q.copy()

    def baseline_action(self) -> np.ndarray:
        """The scenario's static chapter-4 law at the current state, as an action."""
        a = np.asarray(self._task.baseline(self._t, self._q)) / self.action_limit
        return np.clip(a, -1.0, 1.0).astype(np.float32)


class TrackVectorEnv(VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """``num_envs`` :class:`TrackEnv` vehicles stepped in one Rust call.

    Takes :class:`TrackEnv`'s parameters after ``num_envs``. Sub-environment ``i`` draws from
    its own generator, seeded with ``seed + i`` (or the ``i``-th of a list of seeds), so it
    equals a :class:`TrackEnv` reset with that seed. Episodes restart in the step after they
    end (Gymnasium's ``AutoresetMode.NEXT_STEP``): that step ignores the vehicle's action and
    returns its first observation, a zero reward and no termination. ``info`` holds ``t``, and
    where an episode ended ``reason`` (and ``error``) with their ``_reason`` mask.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}  # noqa: RUF012

    def __init__(
        self,
        num_envs: int,
        scenario: str | Scenario | dict[str, Any] = "book-4.3-approximate-linearization",
        inputs: str = "body",
        dt: float = 0.01,
        action_limit: float = 20.0,
        box: float = 10.0,
        start_noise: float = 0.1,
        obs_noise: npt.ArrayLike | None = None,
    ) -> None:
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        self.num_envs = int(num_envs)
        # One environment holds the task and the checked settings; the vehicles are arrays.
        self._env = TrackEnv(scenario, inputs, dt, action_limit, box, start_noise, obs_noise)
        self.single_observation_space = self._env.observation_space
        self.single_action_space = self._env.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs = [seeding.np_random()[0] for _ in range(self.num_envs)]
        self._q = np.tile(np.asarray(self._env._task.q0, dtype=float), (self.num_envs, 1))
        self._t = np.full(self.num_envs, self._env.t0)
        self._done = np.zeros(self.num_envs, dtype=bool)

    def _observe(self) -> np.ndarray:
        env = self._env
        return np.stack(
            [
                _observation(env._task, self._q[i], self._t[i], env._noise, self._rngs[i])
                for i in range(self.num_envs)
            ]
        )

    def _reset_one(self, i: int, options: dict[str, Any] | None) -> None:
        self._q[i] = self._env._start(self._rngs[i], options)
        self._t[i] = self._env.t0

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is not None:
            self._rngs = _generators(seed, self.num_envs)
        for i in range(self.num_envs):
            self._reset_one(i, options)
        self._done[:] = False
        return self._observe(), {"t": self._t.copy()}

    def step(
        self, actions: npt.ArrayLike
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        env = self._env
        a = np.asarray(actions, dtype=float).reshape(self.num_envs, 4)
        if not np.all(np.isfinite(a)):
            raise ValueError("actions must be finite")
        restart = self._done.copy()
        q, errors = env._task.step(self._q, np.clip(a, -1.0, 1.0) * env.action_limit, env.dt)
        rewards = np.zeros(self.num_envs)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        reasons = np.full(self.num_envs, "", dtype=object)
        failures = np.full(self.num_envs, None, dtype=object)
        for i in range(self.num_envs):
            if restart[i]:
                self._reset_one(i, None)
                continue
            self._q[i] = q[i]
            self._t[i] += env.dt
            rewards[i], info = _outcome(env, self._q[i], self._t[i], errors[i])
            reasons[i] = info.get("reason", "")
            failures[i] = info.get("error")
            terminated[i] = reasons[i] != ""
            truncated[i] = not terminated[i] and self._t[i] >= env.tf - 1e-9
        self._done = terminated | truncated
        info_v: dict[str, Any] = {"t": self._t.copy()}
        if np.any(reasons != ""):
            info_v["reason"], info_v["_reason"] = reasons, reasons != ""
            info_v["error"] = failures
            info_v["_error"] = np.array([f is not None for f in failures])
        return self._observe(), rewards, terminated, truncated, info_v

    @property
    def states(self) -> np.ndarray:
        """The configurations ``q``, shape (num_envs, 6) (a copy)."""
        return self._q.copy()

    def baseline_actions(self) -> np.ndarray:
        """The scenario's static chapter-4 law at each current state, as actions."""
        env = self._env
        a = np.stack([env._task.baseline(t, q) for t, q in zip(self._t, self._q, strict=True)])
        return np.clip(a / env.action_limit, -1.0, 1.0).astype(np.float32)
