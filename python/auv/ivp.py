"""Initial value problems: the core's adaptive Dormand-Prince 5(4) on a Python callable.

:func:`integrate` is scipy's ``solve_ivp(method="RK45")`` with the same step-size control,
so it takes the same steps (``nfev``, ``naccept``, ``nreject`` agree with scipy's), run in
Rust. The one visible difference is the layout of the states: ``result.y`` has shape
``(n, len(y0))``, one row per time, where scipy's ``sol.y`` has shape ``(len(y0), n)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Callable

import numpy as np
import numpy.typing as npt

from auv import _auv
from auv._auv import OdeResult, OdeSolution

__all__ = ["OdeResult", "OdeSolution", "integrate"]

EventFunction = Callable[[float, npt.NDArray[np.float64]], float]


def integrate(
    fun: Callable[[float, npt.NDArray[np.float64]], npt.ArrayLike],
    t_span: tuple[float, float],
    y0: npt.ArrayLike,
    *,
    rtol: float = 1e-3,
    atol: float | npt.ArrayLike = 1e-6,
    t_eval: npt.ArrayLike | None = None,
    max_step: float = np.inf,
    first_step: float | None = None,
    events: EventFunction | Sequence[EventFunction] | None = None,
    dense_output: bool = False,
) -> OdeResult:
    """Solve ``dy/dt = fun(t, y)``, ``y(t0) = y0`` with the RK45 method of scipy.

    The explicit Dormand-Prince 5(4) pair with local extrapolation and the step-size control
    of Hairer, Nørsett & Wanner (§II.4), as in ``scipy.integrate.solve_ivp(method="RK45")``
    and MATLAB's ``ode45`` (the integrator of the book's listings).

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y) -> array_like`` of shape ``(len(y0),)``; ``y`` is a new
        float64 array of shape ``(len(y0),)`` at every call. An exception it raises propagates
        unchanged.
    t_span : pair of float
        ``(t0, tf)``; ``tf < t0`` integrates backwards.
    y0 : array_like, shape (n,)
        Initial state (any length).
    rtol : float, optional
        Relative tolerance (default 1e-3; values below ``100 eps`` are raised to it).
    atol : float or array_like, shape (n,), optional
        Absolute tolerance, scalar or per component (default 1e-6).
    t_eval : array_like, optional
        Times at which to report the solution (within `t_span`, monotone in the direction of
        integration); by default, the solver's own steps.
    max_step : float, optional
        Largest allowed step (default ``inf``).
    first_step : float, optional
        First step to try (default: chosen by the solver).
    events : callable or sequence of callables, optional
        Event functions ``g(t, y) -> float`` whose zeros are located; as in scipy, an optional
        attribute ``terminal`` (bool, or the number of occurrences after which to stop) and
        ``direction`` (> 0 rising zeros only, < 0 falling only, 0 both).
    dense_output : bool, optional
        Whether to build the continuous solution ``result.sol``.

    Returns
    -------
    result : OdeResult
        ``t`` (n,), ``y`` (n, len(y0)) (scipy: (len(y0), n)), ``nfev``, ``naccept``,
        ``nreject``, ``status`` (-1 failed, 0 finished, 1 terminal event), ``message``,
        ``success``, ``t_events`` (list of arrays), ``y_events`` (list of arrays of shape
        (k, len(y0))) and ``sol`` (an :class:`OdeSolution`, or None unless `dense_output`).

    Raises
    ------
    ValueError
        For invalid options (non-positive `rtol`, `atol` of the wrong length, `t_eval`
        outside `t_span`, ...) or a `fun` returning the wrong shape.
    TypeError
        When `fun` or an event is not callable, or returns a non-numeric value.

    See Also
    --------
    scipy.integrate.solve_ivp : the reference implementation.

    Notes
    -----
    Differences from scipy: ``y`` is transposed (see above); a right-hand side returning NaN or
    infinity ends the integration with ``status = -1`` (scipy retries a smaller step); a
    failed step does not raise, it returns ``success = False`` with the steps done so far, as
    scipy; without events, ``t_events`` and ``y_events`` are empty lists (scipy: None).

    Examples
    --------
    >>> import numpy as np
    >>> import auv
    >>> r = auv.integrate(lambda t, y: -y, (0.0, 1.0), [1.0, 2.0], rtol=1e-8, atol=1e-10)
    >>> r.y.shape[1], r.status
    (2, 0)
    >>> bool(np.allclose(r.y[-1], np.exp(-1.0) * np.array([1.0, 2.0])))
    True
    """
    return _auv.integrate(
        fun,
        t_span,
        y0,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        max_step=max_step,
        first_step=first_step,
        events=events,
        dense_output=dense_output,
    )
