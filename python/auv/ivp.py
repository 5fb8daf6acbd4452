"""Initial value problems: ``scipy.integrate.solve_ivp(method="RK45")``, run in Rust.

:func:`integrate` takes scipy's arguments and returns scipy's :class:`OdeResult` (a dict with
attribute access, picklable) with the same layout (``y`` of shape ``(n, len(t))``). The
integrator is the core's Dormand-Prince 5(4) with scipy's step-size control, so it takes the
same steps: ``nfev`` and the step times agree with scipy's. The deliberate differences are
listed in the Notes of :func:`integrate`.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from auv import _auv

__all__ = ["OdeResult", "OdeSolution", "integrate"]

EventFunction = Callable[..., float]

_EPS = np.finfo(float).eps
# The options of scipy's RungeKutta solvers; anything else is ignored with a warning, as there.
_SOLVER_OPTIONS = ("max_step", "rtol", "atol", "first_step")


class OdeResult(dict):  # type: ignore[type-arg]
    """The result of :func:`integrate`: scipy's ``OdeResult``, a dict with attribute access.

    Attributes
    ----------
    t : ndarray, shape (n_points,)
        Times.
    y : ndarray, shape (n, n_points)
        Values of the solution at `t`.
    sol : OdeSolution or None
        The continuous solution (``dense_output=True``).
    t_events, y_events : list of ndarray or None
        Per event function, the times of its events and the states there (shape (k, n), or
        (0,) when it never occurred); None without events.
    nfev, njev, nlu : int
        Evaluations of the right-hand side; Jacobian evaluations and LU decompositions
        (always 0: RK45 is explicit).
    naccept, nreject : int
        Accepted and rejected steps (not in scipy's result).
    status : int
        -1 failed, 0 reached the end of `t_span`, 1 a terminal event occurred.
    message : str
        Why the solver stopped.
    success : bool
        ``status >= 0``.
    """

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(name) from e

    __setattr__ = dict.__setitem__  # type: ignore[assignment]
    __delattr__ = dict.__delitem__  # type: ignore[assignment]

    def __dir__(self) -> list[str]:
        return list(self.keys())

    def __repr__(self) -> str:
        if not self:
            return f"{type(self).__name__}()"
        width = max(map(len, self.keys())) + 1
        return "\n".join(f"{k.rjust(width)}: {v!r}" for k, v in self.items())


class OdeSolution:
    """The continuous solution of :func:`integrate` (scipy's ``OdeSolution``).

    Call it with a time (returns shape ``(n,)``) or a 1-D array of ``m`` times (returns
    ``(n, m)``). Between breakpoints it is the quartic interpolant of the step (Shampine's,
    as in scipy); outside ``[t_min, t_max]`` the first or last interpolant is extrapolated,
    as in scipy. Picklable.

    Attributes
    ----------
    ts : ndarray, shape (n_segments + 1,)
        Breakpoints (the step times), increasing or decreasing.
    t_min, t_max : float
        The covered interval.
    n_segments : int
        Number of steps.
    ascending : bool
        Whether `ts` increases.
    """

    def __init__(self, dense: _auv.DenseSolution, n_complex: int | None = None) -> None:
        self._dense = dense
        # For a complex y0 of length n, the dense solution is of the 2n real components.
        self._n_complex = n_complex
        self.ts = dense.ts
        self.n_segments = dense.n_segments
        self.ascending = bool(self.ts[-1] >= self.ts[0])
        self.t_min = float(min(self.ts[0], self.ts[-1]))
        self.t_max = float(max(self.ts[0], self.ts[-1]))

    def __call__(self, t: npt.ArrayLike) -> npt.NDArray[Any]:
        t = np.asarray(t)
        if t.ndim == 0:
            y = self._dense.evaluate_one(float(t))
        elif t.ndim == 1:
            y = self._dense.evaluate(t.astype(float, copy=False))
        else:
            raise ValueError("`t` must be a float or a 1-D array.")
        if self._n_complex is None:
            return y
        n = self._n_complex
        return y[:n] + 1j * y[n:]


def _method_name(method: Any) -> str:
    if isinstance(method, str):
        name = method
    elif inspect.isclass(method) and method.__module__.startswith("scipy.integrate"):
        name = method.__name__  # scipy's solver classes, e.g. scipy.integrate.RK45
    else:
        name = repr(method)
    if name != "RK45":
        raise ValueError(
            f"`method` must be 'RK45' (auv.integrate implements scipy's RK45 only), got "
            f"{name}; use scipy.integrate.solve_ivp for other methods."
        )
    return name


def _validate_tolerances(rtol: Any, atol: Any, n: int) -> tuple[Any, Any]:
    """scipy's ``validate_tol``: small rtol raised with a warning, atol checked."""
    if np.iscomplexobj(rtol) or np.iscomplexobj(atol):
        raise ValueError("`rtol` and `atol` must be real.")
    rtol = np.asarray(rtol, dtype=float)
    if np.any(rtol < 100 * _EPS):
        warnings.warn(
            "At least one element of `rtol` is too small. "
            f"Setting `rtol = np.maximum(rtol, {100 * _EPS})`.",
            stacklevel=3,
        )
        rtol = np.maximum(rtol, 100 * _EPS)
    atol = np.asarray(atol, dtype=float)
    if atol.ndim > 0 and atol.shape != (n,):
        raise ValueError("`atol` has wrong shape.")
    if np.any(atol < 0):
        raise ValueError("`atol` must be positive.")
    return (float(rtol) if rtol.ndim == 0 else rtol), (float(atol) if atol.ndim == 0 else atol)


def _check_t_eval(t_eval: Any, t0: float, tf: float) -> npt.NDArray[np.float64]:
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1:
        raise ValueError("`t_eval` must be 1-dimensional.")
    if np.any(t_eval < min(t0, tf)) or np.any(t_eval > max(t0, tf)):
        raise ValueError("Values in `t_eval` are not within `t_span`.")
    d = np.diff(t_eval)
    if (tf > t0 and np.any(d <= 0)) or (tf < t0 and np.any(d >= 0)):
        raise ValueError("Values in `t_eval` are not properly sorted.")
    return t_eval


def _with_attributes(wrapper: Callable[..., Any], event: Any) -> Callable[..., Any]:
    for name in ("terminal", "direction"):
        if hasattr(event, name):
            setattr(wrapper, name, getattr(event, name))
    return wrapper


def _event_list(events: Any) -> list[Any]:
    if events is None:
        return []
    return [events] if callable(events) else list(events)


def integrate(
    fun: Callable[..., npt.ArrayLike],
    t_span: Sequence[float],
    y0: npt.ArrayLike,
    method: str | type = "RK45",
    t_eval: npt.ArrayLike | None = None,
    dense_output: bool = False,
    events: EventFunction | Sequence[EventFunction] | None = None,
    vectorized: bool = False,
    args: tuple[Any, ...] | None = None,
    **options: Any,
) -> OdeResult:
    """Solve ``dy/dt = fun(t, y)``, ``y(t0) = y0``: scipy's ``solve_ivp(method="RK45")``.

    The explicit Dormand-Prince 5(4) pair with local extrapolation, Shampine's dense output
    and the step-size control of Hairer, Nørsett & Wanner (§II.4), exactly as
    ``scipy.integrate.solve_ivp(method="RK45")`` and MATLAB's ``ode45`` (the integrator of the
    book's listings): the same arguments, the same steps, the same result.

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y, *args) -> array_like`` of shape ``(n,)`` (``(n, 1)`` with
        `vectorized`). ``y`` is a new array at every call. An exception it raises propagates
        unchanged.
    t_span : pair of float
        ``(t0, tf)``; ``tf < t0`` integrates backwards; ``tf`` may be infinite (the
        integration then ends at a terminal event).
    y0 : array_like, shape (n,)
        Initial state, real or complex.
    method : str or scipy solver class, optional
        ``"RK45"`` (default) or ``scipy.integrate.RK45``; other methods raise ``ValueError``.
    t_eval : array_like, optional
        Times at which to report the solution (within `t_span`, sorted in the direction of
        integration); by default, the solver's own steps.
    dense_output : bool, optional
        Whether to build the continuous solution ``result.sol``.
    events : callable or sequence of callables, optional
        Event functions ``g(t, y, *args) -> float`` whose zeros are located, with scipy's
        optional attributes ``terminal`` (bool, or the number of occurrences after which to
        stop) and ``direction`` (> 0 rising zeros only, < 0 falling only, 0 both).
    vectorized : bool, optional
        Whether `fun` takes ``y`` of shape ``(n, k)``; RK45 calls it with ``k = 1``, as scipy.
    args : tuple, optional
        Extra arguments passed to `fun` and to the event functions.
    **options
        ``rtol`` (default 1e-3; float or one per component; values below ``100 eps`` are
        raised to it with a warning), ``atol`` (default 1e-6; float or one per component),
        ``max_step`` (default inf), ``first_step`` (default: chosen by the solver). Other
        options (``jac``, ``min_step``, ...) have no effect on RK45 and are ignored with a
        ``UserWarning``, as in scipy.

    Returns
    -------
    result : OdeResult
        ``t``, ``y`` (shape (n, len(t))), ``sol``, ``t_events``, ``y_events``, ``nfev``,
        ``njev``, ``nlu``, ``status``, ``message``, ``success``, and ``naccept``,
        ``nreject``. When `t_eval` is given and no point of it was reached (an early terminal
        event), ``t`` and ``y`` are empty lists, as in scipy.

    Raises
    ------
    ValueError
        For invalid arguments, with scipy's messages (a ``y0`` that is not finite or not 1-D,
        `t_eval` outside `t_span` or unsorted, a bad ``atol``, ``max_step``, ``first_step``
        or event ``terminal``), or a `fun` returning the wrong shape.
    TypeError
        When `fun` or an event is not callable or returns a non-numeric value, or `args`
        cannot be unpacked.

    See Also
    --------
    scipy.integrate.solve_ivp : the reference implementation.

    Notes
    -----
    Differences from scipy:

    * A right-hand side returning NaN or infinity ends the integration with
      ``status = -1`` and the steps done so far; scipy rejects the step and retries a
      smaller one.
    * An integration to an infinite ``tf`` without a terminal event stops after ten million
      steps with ``status = -1``; scipy runs until memory is exhausted.
    * A complex ``y0`` is integrated as the real system of its real and imaginary parts,
      whose error norm weighs the two parts separately; the steps can differ from scipy's,
      which measures the error by the complex modulus (the accuracy is the same).
    * Only RK45. ``sol.interpolants`` is not offered.

    Examples
    --------
    >>> import numpy as np
    >>> import auv
    >>> r = auv.integrate(lambda t, y: -y, (0.0, 1.0), [1.0, 2.0], rtol=1e-8, atol=1e-10)
    >>> r.y.shape[0], r.status
    (2, 0)
    >>> bool(np.allclose(r.y[:, -1], np.exp(-1.0) * np.array([1.0, 2.0])))
    True
    """
    _method_name(method)
    if np.shape(t_span) != (2,):
        raise ValueError(f"`t_span` must be a pair (t0, tf), got {t_span!r}.")
    t0, tf = map(float, t_span)

    if args is not None:
        try:
            _ = [*(args)]
        except TypeError as exp:
            raise TypeError(
                "Supplied 'args' cannot be unpacked. Please supply `args` as a tuple "
                f"(e.g. `args=({args},)`)"
            ) from exp
        user_fun = fun

        def fun(t: float, y: Any) -> Any:
            return user_fun(t, y, *args)

    if t_eval is not None:
        t_eval = _check_t_eval(t_eval, t0, tf)

    extraneous = [k for k in options if k not in _SOLVER_OPTIONS]
    if extraneous:
        warnings.warn(
            "The following arguments have no effect for a chosen solver: "
            f"{', '.join(f'`{x}`' for x in extraneous)}.",
            stacklevel=2,
        )

    y0 = np.asarray(y0)
    is_complex = np.issubdtype(y0.dtype, np.complexfloating)
    y0 = y0.astype(complex if is_complex else float, copy=False)
    if y0.ndim != 1:
        raise ValueError("`y0` must be 1-dimensional.")
    if not np.isfinite(y0).all():
        raise ValueError("All components of the initial state `y0` must be finite.")
    n = y0.shape[0]

    rtol, atol = _validate_tolerances(options.get("rtol", 1e-3), options.get("atol", 1e-6), n)
    max_step = float(options.get("max_step", np.inf))
    if max_step <= 0:
        raise ValueError("`max_step` must be positive.")
    first_step = options.get("first_step")
    if first_step is not None:
        first_step = float(first_step)
        if first_step <= 0:
            raise ValueError("`first_step` must be positive.")
        if first_step > np.abs(tf - t0):
            raise ValueError("`first_step` exceeds bounds.")

    if vectorized:
        column_fun = fun

        def fun(t: float, y: Any) -> Any:
            return np.asarray(column_fun(t, y[:, None])).ravel()

    event_list = _event_list(events)
    if args is not None:
        event_list = [_with_attributes(lambda t, y, g=g: g(t, y, *args), g) for g in event_list]

    if is_complex:
        fun, event_list, y0, rtol, atol = _as_real_system(fun, event_list, y0, rtol, atol)

    raw = _auv.integrate(
        fun,
        (t0, tf),
        y0,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        max_step=max_step,
        first_step=first_step,
        events=None if events is None else event_list,
        dense_output=dense_output,
    )
    result = OdeResult(raw)
    if is_complex:
        _to_complex(result, n)
    elif result["sol"] is not None:
        result["sol"] = OdeSolution(result["sol"])
    if t_eval is not None and len(result["t"]) == 0:
        result["t"], result["y"] = [], []
    return result


def _as_real_system(
    fun: Callable[..., Any],
    events: list[Any],
    y0: npt.NDArray[np.complex128],
    rtol: Any,
    atol: Any,
) -> tuple[Callable[..., Any], list[Any], npt.NDArray[np.float64], Any, Any]:
    """The real system of the real and imaginary parts of a complex problem."""
    n = y0.shape[0]

    def complex_of(x: npt.NDArray[np.float64]) -> npt.NDArray[np.complex128]:
        return x[:n] + 1j * x[n:]

    def real_fun(t: float, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        f = np.asarray(fun(t, complex_of(x)), dtype=complex)
        return np.concatenate((f.real, f.imag))

    real_events = [_with_attributes(lambda t, x, g=g: g(t, complex_of(x)), g) for g in events]

    def doubled(tol: Any) -> Any:
        return tol if np.ndim(tol) == 0 else np.concatenate((tol, tol))

    x0 = np.concatenate((y0.real, y0.imag))
    return real_fun, real_events, x0, doubled(rtol), doubled(atol)


def _to_complex(result: OdeResult, n: int) -> None:
    """Turns the result of the real system of :func:`_as_real_system` back to complex."""
    y = result["y"]
    result["y"] = y[:n] + 1j * y[n:]
    if result["y_events"] is not None:
        result["y_events"] = [
            ye if ye.ndim == 1 else ye[:, :n] + 1j * ye[:, n:] for ye in result["y_events"]
        ]
    if result["sol"] is not None:
        result["sol"] = OdeSolution(result["sol"], n_complex=n)
