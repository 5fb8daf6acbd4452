"""Reference trajectories of §4.2, given by their flat outputs (eqs. 4.1-4.7).

A reference is defined by the flat outputs ``z_d = (x, y, z, x6)`` and their first two
derivatives; the chained reference state and input follow from eqs. (4.2)-(4.3) and the
reference configuration from the inverse chained form (eq. 4.4). The classes here mirror
``auv_core::reference`` and are validated by it in their constructors; pass them as
``reference=`` to :func:`auv.make_scenario` or :func:`auv.simulate`.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from auv._parts import check, floats

__all__ = ["FlatReference", "Helix", "Sinusoid", "StraightLine", "Waypoints"]


class _Reference:
    _kind = ""

    def to_dict(self) -> dict[str, Any]:
        """The ``[reference]`` table of a scenario."""
        return {"kind": self._kind, **self._fields()}

    def _fields(self) -> dict[str, Any]:
        raise NotImplementedError

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._fields().items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Reference) and self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]


class Sinusoid(_Reference):
    """The sinusoid of eq. (4.7): ``x = x0 + s t, y = y0 + a sin ωt, z = z0``.

    Parameters
    ----------
    amplitude : float
        ``a`` (m).
    omega : float
        ``ω`` (rad/s).
    speed : float, optional
        ``s`` (m/s), nonzero (default 1).
    origin : array_like, shape (3,), optional
        ``(x0, y0, z0)`` (m), default the origin.

    Raises
    ------
    ValueError
        Naming the parameter, for a non-finite value or a zero speed.

    Examples
    --------
    >>> import auv
    >>> auv.reference.Sinusoid(amplitude=1.0, omega=3.14, origin=[0, 0, 1]).to_dict()["kind"]
    'sinusoid'
    """

    _kind = "sinusoid"

    def __init__(
        self,
        amplitude: float,
        omega: float,
        speed: float = 1.0,
        origin: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> None:
        self.amplitude = float(amplitude)
        self.omega = float(omega)
        self.speed = float(speed)
        self.origin = floats(np.asarray(origin).ravel(), 3, "origin")
        check("reference", self.to_dict())

    def _fields(self) -> dict[str, Any]:
        return {
            "amplitude": self.amplitude,
            "omega": self.omega,
            "speed": self.speed,
            "origin": self.origin,
        }


class StraightLine(_Reference):
    """The straight line ``p(t) = start + velocity t`` (§4.2).

    Parameters
    ----------
    start : array_like, shape (3,)
        Start point (m).
    velocity : array_like, shape (3,)
        Constant velocity (m/s), with a nonzero x component (the chained form, eq. 3.23,
        needs ``ẋ ≠ 0``).

    Raises
    ------
    ValueError
        Naming the parameter, for a non-finite value or a zero x-velocity.

    Examples
    --------
    >>> import auv
    >>> auv.reference.StraightLine(start=[0, 0, 1], velocity=[1, 0.5, 0]).to_dict()["kind"]
    'line'
    """

    _kind = "line"

    def __init__(self, start: npt.ArrayLike, velocity: npt.ArrayLike) -> None:
        self.start = floats(np.asarray(start).ravel(), 3, "start")
        self.velocity = floats(np.asarray(velocity).ravel(), 3, "velocity")
        check("reference", self.to_dict())

    def _fields(self) -> dict[str, Any]:
        return {"start": self.start, "velocity": self.velocity}


class Helix(_Reference):
    """A helix about an axis parallel to x, advancing at `speed` (§4.2).

    Parameters
    ----------
    radius : float
        Radius (m), ``>= 0``.
    omega : float
        Turn rate (rad/s).
    speed : float
        Advance along x (m/s), nonzero.
    origin : array_like, shape (3,), optional
        Origin (m), default the origin.

    Raises
    ------
    ValueError
        Naming the parameter, for a non-finite value, a negative radius or a zero speed.

    Examples
    --------
    >>> import auv
    >>> auv.reference.Helix(radius=2.0, omega=0.5, speed=1.0).radius
    2.0
    """

    _kind = "helix"

    def __init__(
        self,
        radius: float,
        omega: float,
        speed: float,
        origin: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> None:
        self.radius = float(radius)
        self.omega = float(omega)
        self.speed = float(speed)
        self.origin = floats(np.asarray(origin).ravel(), 3, "origin")
        check("reference", self.to_dict())

    def _fields(self) -> dict[str, Any]:
        return {
            "radius": self.radius,
            "omega": self.omega,
            "speed": self.speed,
            "origin": self.origin,
        }


class Waypoints(_Reference):
    """A path through waypoints flown within the vehicle's limits (``docs/guidance.md``), as
    the flat outputs of §4.2 (eq. 4.1).

    Legs joined by fillets of `turn_radius`, flown at `speed`, slowed for the turns to the
    turn rate `max_turn_rate_deg` within the along-track acceleration `max_acceleration`
    (``auv_core::guidance::PathReference``). The chained trackers need the course within ±90°
    of north along the whole path.

    Parameters
    ----------
    waypoints : array_like, shape (n, 3)
        ``[north, east, down]`` (m), two or more.
    speed : float
        Cruise speed (m/s).
    turn_radius : float
        Fillet radius (m, >= 0).
    max_turn_rate_deg : float, optional
        Largest turn rate (degrees per second); default ``speed / turn_radius``.
    max_acceleration : float, optional
        Largest along-track acceleration (m/s², default 0.1).
    max_dive_angle_deg : float, optional
        Largest dive or climb angle of a leg (degrees, default 30).

    Raises
    ------
    ValueError
        Naming the parameter (``reference.waypoints`` with the index of a bad waypoint).

    Examples
    --------
    >>> import auv
    >>> w = auv.reference.Waypoints([[0, 0, 5], [100, 0, 5], [180, 50, 8]], speed=1.2,
    ...                             turn_radius=20.0)
    >>> w.to_dict()["kind"]
    'waypoints'
    """

    _kind = "waypoints"

    def __init__(
        self,
        waypoints: npt.ArrayLike,
        speed: float,
        turn_radius: float,
        max_turn_rate_deg: float | None = None,
        max_acceleration: float = 0.1,
        max_dive_angle_deg: float = 30.0,
    ) -> None:
        points = np.asarray(waypoints, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"waypoints must have shape (n, 3), got {points.shape}")
        self.waypoints = [[float(v) for v in p] for p in points]
        self.speed = float(speed)
        self.turn_radius = float(turn_radius)
        self.max_turn_rate_deg = None if max_turn_rate_deg is None else float(max_turn_rate_deg)
        self.max_acceleration = float(max_acceleration)
        self.max_dive_angle_deg = float(max_dive_angle_deg)
        check("reference", self.to_dict())

    def _fields(self) -> dict[str, Any]:
        fields: dict[str, Any] = {
            "waypoints": self.waypoints,
            "speed": self.speed,
            "turn_radius": self.turn_radius,
            "max_acceleration": self.max_acceleration,
            "max_dive_angle_deg": self.max_dive_angle_deg,
        }
        if self.max_turn_rate_deg is not None:
            fields["max_turn_rate_deg"] = self.max_turn_rate_deg
        return fields


FlatOutputs = tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike]


class FlatReference:
    """A reference given by a Python function of time returning its flat outputs (eq. 4.1).

    Parameters
    ----------
    fun : callable
        ``fun(t) -> (value, rate, accel)``, three array_likes of shape (4,): the flat outputs
        ``(x, y, z, x6)`` (``x6`` the chained coordinate of roll, eq. 3.23) and their first
        two time derivatives. ``ẋ`` must not vanish (eq. 4.3). It is called from the
        integrator with the GIL held; an exception it raises propagates from
        :func:`auv.simulate` unchanged.

    Raises
    ------
    TypeError
        When `fun` is not callable.

    Examples
    --------
    >>> import numpy as np
    >>> import auv
    >>> ref = auv.reference.FlatReference(
    ...     lambda t: ([t, np.sin(t), 1.0, 0.0], [1.0, np.cos(t), 0.0, 0.0],
    ...                [0.0, -np.sin(t), 0.0, 0.0]))
    >>> r = auv.simulate(auv.Scenario.builtin("book-4.3"), reference=ref)
    >>> r.success
    True
    """

    def __init__(self, fun: Callable[[float], FlatOutputs]) -> None:
        if not callable(fun):
            raise TypeError(f"fun must be callable as fun(t), got {type(fun).__name__}")
        self.fun = fun

    def __call__(self, t: float) -> FlatOutputs:
        return self.fun(t)

    def __repr__(self) -> str:
        return f"FlatReference({self.fun!r})"
