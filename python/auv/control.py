"""Trajectory planning with python-control's ``flatsys`` on the AUV's flat outputs (§4.2).

The chained system (3.24) is differentially flat with the outputs ``z = (x, y, z, x6)`` (the
position and the chained roll coordinate, eqs. 4.1-4.3). :func:`flat_system` is that system as a
``control.flatsys.FlatSystem``, with the forward and reverse maps of the core
(``auv_core::reference::FlatOutputs``), so ``control.flatsys.point_to_point`` and
``solve_flat_ocp`` plan AUV trajectories; :func:`flat_reference` turns a plan into a reference
that :func:`auv.simulate` tracks with the book's controllers.

To have a flag of two derivatives for each output, the flat system carries the inputs ``u1``
and ``u4`` as states (the dynamic extension of §4.4, here of both), driven by their rates:

* state ``(x1, ..., x6, u1, u4)``: the chained state and the two extended inputs;
* input ``(du1, u2, u3, du4)``: ``du1 = u̇1``, ``du4 = u̇4`` and the chained ``u2``, ``u3``;
* flag of each output: ``[z_i, ż_i, z̈_i]``.

The chained form is singular where ``u1 = ẋ = 0`` (the vehicle stopped, or its yaw at ±90°), so
a plan runs between moving states: :func:`flat_state` gives the state of a vehicle cruising
with a configuration and body velocity.

python-control is an optional dependency: ``pip install 'auv[control]'``.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from auv import _auv
from auv.transforms import chained_inputs, to_chained

__all__ = ["INPUTS", "OUTPUTS", "STATES", "flat_reference", "flat_state", "flat_system"]

STATES = ["x1", "x2", "x3", "x4", "x5", "x6", "u1", "u4"]
INPUTS = ["du1", "u2", "u3", "du4"]
OUTPUTS = ["x", "y", "z", "x6"]


def _control() -> Any:
    try:
        import control.flatsys
    except ImportError as e:
        raise ImportError("auv.control needs python-control: pip install 'auv[control]'") from e
    return control


def _forward(x: npt.ArrayLike, u: npt.ArrayLike, params: Any = None) -> list[Any]:
    """The flag ``[z_i, ż_i, z̈_i]`` of each flat output at the state `x` and input `u`."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    chained_u = [x[6], u[1], u[2], x[7]]
    value, rate, accel = _auv.flat_outputs(x[:6], chained_u, float(u[0]), float(u[3]))
    return [np.array([value[i], rate[i], accel[i]]) for i in range(4)]


def _reverse(zflag: Any, params: Any = None) -> tuple[Any, Any]:
    """The state and input of the flags (eqs. 4.2-4.3); ``SingularityError`` where ``ẋ = 0``."""
    z = np.asarray([np.asarray(f, dtype=float)[:3] for f in zflag])
    x, u = _auv.flat_chained(z[:, 0], z[:, 1], z[:, 2])
    state = np.concatenate((x, [u[0], u[3]]))
    return state, np.array([z[0, 2], u[1], u[2], z[3, 2]])


def _update(t: float, x: npt.ArrayLike, u: npt.ArrayLike, params: Any = None) -> Any:
    """The extended chained system: (3.24) with ``u̇1 = du1``, ``u̇4 = du4``."""
    x1, x2, x3, x4, x5, x6, u1, u4 = np.asarray(x, dtype=float)
    du1, u2, u3, du4 = np.asarray(u, dtype=float)
    return np.array([u1, u2, x2 * u1, u3, x4 * u1, u4, du1, du4])


def flat_system(name: str = "auv") -> Any:
    """The chained AUV kinematics (3.24) as a python-control ``FlatSystem``.

    Parameters
    ----------
    name : str, optional
        The system's name.

    Returns
    -------
    control.flatsys.FlatSystem
        States :data:`STATES`, inputs :data:`INPUTS`, outputs :data:`OUTPUTS` (the flat
        outputs, eq. 4.1); ``forward`` and ``reverse`` are the core's maps of eqs. (4.2)-(4.3),
        and the update function the extended chained system, so the system also simulates
        with ``control.input_output_response``.

    Raises
    ------
    ImportError
        Without python-control (``pip install 'auv[control]'``).

    See Also
    --------
    flat_state : the state and input of a cruising vehicle.
    flat_reference : a plan as a reference for :func:`auv.simulate`.

    Examples
    --------
    >>> import auv.control
    >>> sys = auv.control.flat_system()  # doctest: +SKIP
    >>> sys.nstates, sys.ninputs, sys.noutputs  # doctest: +SKIP
    (8, 4, 4)
    """
    control = _control()
    return control.flatsys.FlatSystem(
        _forward,
        _reverse,
        updfcn=_update,
        inputs=INPUTS,
        outputs=OUTPUTS,
        states=STATES,
        name=name,
    )


def flat_state(q: npt.ArrayLike, v: npt.ArrayLike) -> tuple[Any, Any]:
    """The state and input of :func:`flat_system` for a vehicle at the configuration `q` with
    the body inputs `v` held constant.

    Parameters
    ----------
    q : array_like, shape (6,)
        Configuration ``[x, y, z, roll, pitch, yaw]`` (m, rad).
    v : array_like, shape (4,)
        Body inputs (surge speed and the three angular rates, eq. 3.6).

    Returns
    -------
    state : numpy.ndarray, shape (8,)
        ``(to_chained(q), u1, u4)`` with ``u = chained_inputs(q, v)`` (eqs. 3.23, 3.25).
    input : numpy.ndarray, shape (4,)
        ``(0, u2, u3, 0)``.

    Raises
    ------
    auv.SingularityError
        At a singular configuration of the chained form.

    See Also
    --------
    flat_system : the system whose state this is.
    auv.transforms.to_chained, auv.transforms.chained_inputs : the maps used.

    Examples
    --------
    >>> import auv.control
    >>> s, i = auv.control.flat_state([0, 0, 5, 0, 0, 0], [1.5, 0, 0, 0])
    >>> float(s[6]), float(s[4])
    (1.5, 5.0)
    """
    q = np.asarray(q, dtype=float)
    x = to_chained(q)
    u = chained_inputs(q, np.asarray(v, dtype=float))
    return np.concatenate((x, [u[0], u[3]])), np.array([0.0, u[1], u[2], 0.0])


def flat_reference(
    trajectory: Any,
) -> Callable[[float], tuple[npt.NDArray[np.float64], ...]]:
    """A planned trajectory as a reference for :func:`auv.simulate`.

    Parameters
    ----------
    trajectory : control.flatsys.SystemTrajectory
        A plan of :func:`flat_system` (from ``point_to_point`` or ``solve_flat_ocp``).

    Returns
    -------
    callable
        ``f(t) -> (value, rate, accel)``: the flat outputs ``(x, y, z, x6)`` of the plan at
        time ``t`` and their two derivatives, the ``reference=`` of :func:`auv.simulate`.

    Raises
    ------
    auv.SingularityError
        From :func:`auv.simulate`, where the plan stops (``ẋ = 0``), as for any reference.

    See Also
    --------
    flat_system : the system planned with.
    auv.reference.FlatReference : a reference from Python functions of time.

    Examples
    --------
    >>> import control.flatsys as fs  # doctest: +SKIP
    >>> plan = fs.point_to_point(auv.control.flat_system(), 10.0, x0, u0, xf, uf,
    ...                          basis=fs.BezierFamily(8, 10.0))  # doctest: +SKIP
    >>> r = auv.simulate("book-4.4", reference=auv.control.flat_reference(plan))  # doctest: +SKIP
    """

    def reference(t: float) -> tuple[npt.NDArray[np.float64], ...]:
        x, u = trajectory.eval([t])
        flags = _forward(x[:, 0], u[:, 0])
        return tuple(np.array([f[k] for f in flags]) for k in range(3))

    return reference
