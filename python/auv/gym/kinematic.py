"""The book's kinematic vehicle: :class:`TrackEnv`, tracking a reference or stabilizing.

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

from auv import _auv
from auv.gym.path_following import _scenario
from auv.simulation import Scenario

__all__ = ["TrackEnv"]


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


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

    def _error(self) -> tuple[np.ndarray, np.ndarray]:
        q_d, v_d = self._task.reference(self._t)
        e = self._q - np.asarray(q_d)
        e[3:] = _wrap(e[3:])
        return e, np.asarray(v_d)

    def _obs(self) -> np.ndarray:
        e, v_d = self._error()
        obs = np.concatenate([e, v_d, [self._t]])
        if np.any(self._noise > 0):
            obs = obs + self.np_random.normal(0.0, self._noise)
        return obs.astype(np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if options is not None and "q0" in options:
            self._q = np.asarray(options["q0"], dtype=float).copy()
        else:
            noise = self.np_random.uniform(-self.start_noise, self.start_noise, 6)
            self._q = np.asarray(self._task.q0, dtype=float) + noise
        self._t = self.t0
        return self._obs(), {"t": self._t}

    def step(self, action: npt.ArrayLike) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = np.asarray(action, dtype=float).reshape(1, 4)
        if not np.all(np.isfinite(a)):
            raise ValueError("action must be finite")
        q, errors = self._task.step(
            self._q[np.newaxis], np.clip(a, -1.0, 1.0) * self.action_limit, self.dt
        )
        info: dict[str, Any] = {}
        if errors[0] is not None:
            kind = "singularity" if isinstance(errors[0], _auv.SingularityError) else "domain"
            info["error"], info["reason"] = errors[0], kind
        self._q = np.array(q[0])
        self._t += self.dt
        e, _ = self._error()
        reward = -(e[:3] @ e[:3] + 0.1 * (e[3:] @ e[3:])) * self.dt
        if "reason" not in info and np.linalg.norm(e[:3]) > self.box:
            info["reason"] = "box"
        info["t"] = self._t
        truncated = "reason" not in info and self._t >= self.tf - 1e-9
        return self._obs(), float(reward), "reason" in info, bool(truncated), info

    @property
    def state(self) -> np.ndarray:
        """The configuration ``q`` (a copy)."""
        return self._q.copy()

    def baseline_action(self) -> np.ndarray:
        """The scenario's static chapter-4 law at the current state, as an action."""
        a = np.asarray(self._task.baseline(self._t, self._q)) / self.action_limit
        return np.clip(a, -1.0, 1.0).astype(np.float32)
