"""Paths and line-of-sight guidance (``docs/guidance.md``; Fossen 2021, ch. 12).

:class:`Path` is a 3-D path of straight legs and helical arcs parametrized by arc length, in
North-East-Down: through waypoints with fillets of a turn radius, a helix or circle, or a
lawnmower survey. It evaluates points, tangents, the course and flight-path angle, the
curvature, the track errors of positions and their closest points, vectorized over arrays.
:class:`LineOfSight` is the plain, integral or adaptive LOS law. Both are the core's
(``auv_core::guidance``).

Examples
--------
>>> import numpy as np
>>> import auv
>>> path = auv.guidance.Path.from_waypoints([[0, 0, 5], [100, 0, 5], [150, 80, 8]],
...                                         turn_radius=15.0)
>>> len(path.segments), round(path.length, 3)
(3, 192.941)
>>> path.errors(50.0, [50.0, 2.0, 6.0])  # along, cross (starboard), vertical (below)
array([0., 2., 1.])
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from auv import _auv

__all__ = ["LineOfSight", "Path"]

Path = _auv.Path
Path.__doc__ = """A path parametrized by its arc length ``s`` (m), north-east-down.

Build one with :meth:`from_waypoints` (legs joined by fillets of the turn radius, the course
continuous, depth linear along each leg), :meth:`helix` (a circle when ``z_start == z_end``)
or :meth:`survey` (a lawnmower). Every method taking ``s`` accepts a float or a 1-D array;
beyond its ends the path continues along its end tangents.

Methods
-------
from_waypoints(waypoints, turn_radius=0.0, max_dive_angle=pi/2)
    ``waypoints`` of shape (n, 3); ``ValueError`` naming ``waypoints`` with the index of a
    repeated or vertical waypoint, a turn back on its leg, a turn tighter than the radius
    allows, a leg steeper than ``max_dive_angle`` (rad).
helix(center, radius, z_start, z_end, turns=1.0, start_angle=0.0, starboard=True)
    ``turns`` turns of ``radius`` about ``center`` (north, east).
survey(origin, course, length, width, spacing, depth=None, *, altitude=None, seabed=None, \
starboard=True, turn_radius=0.0, max_dive_angle=pi/2)
    ``floor(width / spacing) + 1`` lines of ``length`` along ``course`` (rad), flown out and
    back at ``depth``, or at ``altitude`` above the planar ``seabed``
    ``{"depth": d0, "gradient": [g_north, g_east]}`` (the seabed's depth
    ``d0 + g_north x + g_east y``, as a scenario's ``[seabed]``); the U-turns need
    ``spacing >= 2 turn_radius``.
point(s), tangent(s)
    Shape (3,) or (n, 3).
course(s), flight_path_angle(s), curvature(s)
    Course ``chi_p`` (rad, from north towards east), flight-path angle (rad, positive
    climbing), signed horizontal curvature (1/m, positive turning to starboard).
errors(s, p)
    ``[along, cross, vertical]`` of positions ``p`` relative to the points at ``s``: ahead,
    to starboard and below positive.
closest(p)
    Arc lengths of the nearest points.
segment_at(s)
    The index of the segment holding ``s``.

Attributes
----------
length : float
    Total arc length (m).
segments : list of dict
    ``{"kind": "line", "start", "end"}`` or ``{"kind": "arc", "center", "radius",
    "start_angle", "sweep", "z_start", "z_end"}``.
segment_starts : ndarray
    Arc length at the start of each segment, and the total length last.
"""


class LineOfSight:
    """A line-of-sight guidance law (Fossen 2021, §12.4): the desired angle from a track error.

    ``plain`` (eq. 12.77): ``chi_p - atan(e / lookahead)``; ``integral`` (Børhaug, Pavlov &
    Pettersen 2008): ``chi_p - atan((e + sigma e_i) / lookahead)`` with
    ``de_i/dt = lookahead e / ((e + sigma e_i)**2 + lookahead**2)``; ``adaptive`` (Fossen &
    Lekkas 2017): ``chi_p - beta - atan(e / lookahead)`` with
    ``dbeta/dt = gamma lookahead e / sqrt(lookahead**2 + e**2)``. In a constant current plain
    LOS settles at the cross-track error ``lookahead tan(beta_c)`` (``beta_c`` the crab angle);
    the integral and adaptive laws drive it to zero.

    Parameters
    ----------
    lookahead : float
        Lookahead distance (m, > 0).
    law : {"plain", "integral", "adaptive"}
        The law.
    gain : float, optional
        ``sigma`` (integral) or ``gamma`` (adaptive), > 0.

    Raises
    ------
    ValueError
        Naming ``lookahead``, ``sigma``, ``gamma`` or ``law``.

    Examples
    --------
    >>> import auv
    >>> los = auv.guidance.LineOfSight(10.0, "plain")
    >>> angle, rate = los.command(0.0, 10.0)
    >>> round(float(angle), 6)  # 45° to port of a northbound path, 10 m to starboard of it
    -0.785398
    """

    def __init__(self, lookahead: float, law: str = "plain", gain: float | None = None) -> None:
        self.lookahead = float(lookahead)
        self.law = law
        self.gain = None if gain is None else float(gain)
        self.command(0.0, 0.0)  # validates, with the core's messages

    def command(
        self, path_angle: npt.ArrayLike, error: npt.ArrayLike, state: npt.ArrayLike = 0.0
    ) -> tuple[Any, Any]:
        """The desired angle and the rate of the law's state.

        Parameters
        ----------
        path_angle : float or array_like
            The path's course ``chi_p`` (or flight-path angle for the vertical law, rad).
        error : float or array_like
            The track error (m): the cross-track error, or minus the vertical-track error.
        state : float or array_like, optional
            The law's state (``e_i`` or ``beta``; unused by plain LOS).

        Returns
        -------
        angle, rate : float or numpy.ndarray
            The desired angle (rad, not wrapped) and the state's rate.
        """
        shape = np.broadcast(np.asarray(path_angle), np.asarray(error), np.asarray(state)).shape
        if shape == ():
            return _auv.los_command(
                self.lookahead,
                self.law,
                float(path_angle),
                float(error),
                float(state),  # type: ignore[arg-type]
                gain=self.gain,
            )
        a, e, x = (np.broadcast_to(np.asarray(v, dtype=float), shape).ravel()
                   for v in (path_angle, error, state))  # fmt: skip
        angle, rate = _auv.los_command(self.lookahead, self.law, a, e, x, gain=self.gain)
        return np.reshape(angle, shape), np.reshape(rate, shape)

    def __repr__(self) -> str:
        gain = "" if self.gain is None else f", gain={self.gain!r}"
        return f"LineOfSight({self.lookahead!r}, {self.law!r}{gain})"
