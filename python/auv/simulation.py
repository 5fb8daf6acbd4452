"""Closed-loop runs: scenarios, :func:`simulate` and :func:`simulate_many`.

A :class:`Scenario` is a validated description of one run of chapter 4 of Wadoo & Kachroo:
the kinematic vehicle (eqs. 3.6-3.13), a reference built from flat outputs (eqs. 4.1-4.6), a
controller (§4.3 approximate linearization, eqs. 4.11-4.19; §4.4 dynamic feedback
linearization, eqs. 4.20-4.34; §4.5 time-varying point stabilization, eqs. 4.35-4.45), the
initial state, the time span and the integrator settings. Scenarios are read from the TOML
files of ``examples/scenarios/`` (:meth:`Scenario.from_toml`), from dicts with the same tables
(:meth:`Scenario.from_dict`), from the built-ins (:meth:`Scenario.builtin`,
:func:`scenarios`), or made from Python objects (:func:`make_scenario`).

:func:`simulate` runs one scenario in Rust and returns a :class:`Result` of numpy arrays;
:func:`simulate_many` runs many in parallel.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from typing import Any, Callable, Union

import numpy as np
import numpy.typing as npt

from auv import _auv
from auv._auv import MonteCarloResult, Result, Scenario, scenarios

__all__ = [
    "MonteCarloResult",
    "Result",
    "Scenario",
    "make_scenario",
    "monte_carlo",
    "scenarios",
    "simulate",
    "simulate_many",
]

ScenarioLike = Union[Scenario, Mapping[str, Any], str, "os.PathLike[str]"]
ReferenceFunction = Callable[[float], Any]


def _as_scenario(scenario: ScenarioLike) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, Mapping):
        return Scenario.from_dict(dict(scenario))
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.from_toml(scenario)
    raise TypeError(
        "scenario must be an auv.Scenario, a dict or the path of a TOML file, "
        f"got {type(scenario).__name__}"
    )


def make_scenario(
    *,
    controller: Any,
    reference: Any = None,
    q0: npt.ArrayLike | None = None,
    chained: npt.ArrayLike | None = None,
    power: npt.ArrayLike | None = None,
    t_span: tuple[float, float] = (0.0, 10.0),
    step: float | None = 0.01,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    name: str = "python",
    description: str = "",
    uncertainty: Mapping[str, Any] | None = None,
    disturbance: Mapping[str, Any] | None = None,
) -> Scenario:
    """Make a scenario from Python objects instead of a TOML file.

    Parameters
    ----------
    controller : auv.controllers object or dict
        :class:`~auv.controllers.ApproximateLinearization`, ``DynamicFeedbackLinearization``
        or ``TimeVaryingPointStabilization``:
        the control law of §4.3 (eqs. 4.11-4.19), §4.4 (eqs. 4.20-4.34) or §4.5
        (eqs. 4.35-4.45); or a dict with its ``[controller]`` table.
    reference : auv.reference.Sinusoid, StraightLine, Helix or dict, optional
        The reference of a tracking controller (eqs. 4.1-4.7); none for a point stabilizer.
        (A Python-callable reference, :class:`auv.reference.FlatReference`, is passed to
        :func:`simulate` instead: a scenario stores data only.)
    q0 : array_like, shape (6,), optional
        Initial configuration ``[x, y, z, φ, θ, ψ]``.
    chained : array_like, shape (6,), optional
        Initial chained state (eq. 3.23), instead of `q0`.
    power : array_like, shape (6,), optional
        Initial power-form state ``[y1, y2, y3, y4, z1, z2]`` (eq. 4.37), instead of `q0`.
    t_span : pair of float, optional
        ``(start, end)`` of the run (default ``(0, 10)``).
    step : float or None, optional
        Output step (default 0.01); None reports the solver's steps.
    rtol : float, optional
        Relative tolerance (default 1e-6).
    atol : float, optional
        Absolute tolerance (default 1e-9).
    name : str, optional
        The scenario's name.
    description : str, optional
        A description.
    uncertainty : dict, optional
        The ``[uncertainty]`` table of chapter 6: ``{"input": {...}, "force": {...}}``, each
        with ``bias``, ``amplitude``, ``omega``, ``phase`` (4 channels) and optionally
        ``random = {"amplitude": [...], "cutoff": rad/s, "seed": int}``; ``force`` needs
        :class:`~auv.controllers.Backstepping`.
    disturbance : dict, optional
        The ``[disturbance]`` table: the same fields, on the body inputs.

    Returns
    -------
    scenario : Scenario
        The validated scenario.

    Raises
    ------
    auv.ScenarioError
        When the parts do not make a valid scenario (``.key`` names the offending entry).
    ValueError
        When not exactly one of `q0`, `chained` and `power` is given.

    See Also
    --------
    Scenario.from_dict : the same from a dict.

    Examples
    --------
    >>> import auv
    >>> s = auv.make_scenario(
    ...     controller=auv.controllers.ApproximateLinearization(poles=[-2.0] * 6),
    ...     reference=auv.reference.Sinusoid(amplitude=1.0, omega=3.14, origin=[0, 0, 1]),
    ...     chained=[1.0, 3.14, 2.0, 0.0, 3.0, 0.0],
    ...     t_span=(0.0, 5.0),
    ... )
    >>> auv.simulate(s).success
    True
    """
    given = {k: v for k, v in (("q", q0), ("chained", chained), ("power", power)) if v is not None}
    if len(given) != 1:
        raise ValueError("give exactly one of q0, chained and power")
    initial = {k: np.asarray(v, dtype=float).tolist() for k, v in given.items()}
    spec: dict[str, Any] = {
        "name": name,
        "description": description,
        "controller": _table(controller, "controller"),
        "initial": initial,
        "time": {"start": float(t_span[0]), "end": float(t_span[1])},
        "solver": {"rtol": float(rtol), "atol": float(atol)},
    }
    if step is not None:
        spec["time"]["step"] = float(step)
    if reference is not None:
        spec["reference"] = _table(reference, "reference")
    model_dict = getattr(controller, "model_dict", None)
    if callable(model_dict):
        spec["model"] = dict(model_dict())
    if uncertainty is not None:
        spec["uncertainty"] = {k: dict(v) for k, v in uncertainty.items()}
    if disturbance is not None:
        spec["disturbance"] = dict(disturbance)
    return Scenario.from_dict(spec)


def _table(part: Any, what: str) -> dict[str, Any]:
    if isinstance(part, Mapping):
        return dict(part)
    to_dict = getattr(part, "to_dict", None)
    if callable(to_dict):
        return dict(to_dict())
    raise TypeError(f"{what} must be an auv.{what} object or a dict, got {type(part).__name__}")


def simulate(
    scenario: ScenarioLike | None = None,
    *,
    rtol: float | None = None,
    atol: float | None = None,
    t_eval: npt.ArrayLike | None = None,
    reference: Any = None,
    ignore_errors: bool = False,
    **parts: Any,
) -> Result:
    """Run a closed loop of chapter 4: the vehicle kinematics (eq. 3.6) under a controller.

    The real kinematics ``q̇ = G(q) F(q)⁻¹ u`` (eqs. 3.6-3.25) are integrated with the
    controller in the loop (RK45, as :func:`auv.integrate`), on the calling thread, with the
    GIL released unless the reference is a Python callable. For many runs at once use
    :func:`simulate_many`, which runs one per core.

    Parameters
    ----------
    scenario : Scenario, dict or path, optional
        The run; omit it to make one from keyword arguments (see `parts`).
    rtol : float, optional
        Relative tolerance, instead of the scenario's ``solver.rtol``.
    atol : float, optional
        Absolute tolerance, instead of the scenario's ``solver.atol``.
    t_eval : array_like, optional
        Output times (within the time span, increasing), instead of the scenario's grid.
    reference : callable or auv.reference object, optional
        A reference that replaces the scenario's: a callable ``f(t) -> (value, rate, accel)``
        returning the flat outputs ``(x, y, z, x6)`` and their first two derivatives (eq. 4.1),
        e.g. :class:`auv.reference.FlatReference`, called with the GIL (an exception it raises
        propagates unchanged, with the partial :class:`Result` as ``err.result`` when the
        exception takes attributes); or a built-in reference object.
    ignore_errors : bool, optional
        Return the partial :class:`Result` (``success=False``) instead of raising when the run
        ends early (as python-control).
    **parts
        Without `scenario`: the keyword arguments of :func:`make_scenario` (``controller``,
        ``q0``, ``chained`` or ``power``, ``t_span``, ``step``, ...).

    Returns
    -------
    result : Result
        ``t`` (n,), ``q`` (n, 6), ``v`` (n, 4), ``x`` (n, 6), ``u`` (n, 4), ``zeta`` (n, k),
        ``q_ref``, ``v_ref``, ``x_ref``, ``u_ref``, ``q_error = q − q_ref`` (angles wrapped),
        ``x_error``, ``u_error``, ``stats`` (``nfev``, ``naccept``, ``nreject``), ``status``
        (0 finished, -1 failed), ``message``, ``success``. For a point stabilizer (§4.5) the
        reference is the origin (zeros). On the REMUS 100 6-DOF model
        (``[model] kind = "remus100"``) also ``nu`` (n, 6), the body velocity
        ``[u, v, w, p, q, r]``, ``tau`` (n, 6), the force ``[X, 0, 0, K, M, N]``, ``sideslip``
        (n,) ``= atan2(v, u)`` and ``angle_of_attack`` (n,) ``= atan2(w, u)``; there ``v`` is
        the kinematic controller's command ``v_c``, which the inner velocity loop makes
        ``nu[:, [0, 3, 4, 5]]`` follow. For the other models these four are None. With
        ``[model.actuators]`` (the REMUS 100 driven by its propeller and fins) also
        ``shaft_speed`` (n,) (rev/s) and ``fins`` (n, 4) (rad; upper and lower rudder, port
        and starboard stern plane), the allocation's commands ``shaft_speed_command`` (n,)
        and ``fin_commands`` (n, 4), the equivalent force on ``[X, K, M, N]`` the velocity
        loop wants, ``tau_wanted`` (n, 4), and the one the actuators give,
        ``tau_achieved`` (n, 4), the limits reached, ``saturation`` (n, 9) bool (column 0
        the shaft, 1-4 the fins' angle limits, 5-8 their rate limits), ``saturated`` (n,)
        bool (any of them) and ``time_saturated`` (s), the sum of ``t[i+1] - t[i]`` over
        the saturated samples ``i``; without actuators these nine are None.

        On the kinematic models the run keeps ``t``, ``q`` and ``zeta``; ``v``, ``x``,
        ``u``, the references and the errors follow from them and are computed when one of
        them is first read (all ten at once, with the GIL released): the same numbers, bit
        for bit, that a run computing them at every sample gives, so a call that reads only
        the states does not pay for the rest. A sample that cannot be computed (a state or
        reference singular exactly at an output time, between the integrator's checks)
        raises its typed error when they are read. (With a Python `reference` callable,
        every column is computed during the run, where the callable is called.)

    Raises
    ------
    auv.SingularityError
        When the run reaches a singularity (e.g. ``ζ₁ → 0`` of the compensator, eq. 4.27);
        ``err.result`` is the partial :class:`Result`.
    auv.IntegrationError
        When the integrator fails, or the closed loop meets an invalid value part-way (a
        reference callable returning NaN at some time, say: ``err.time`` is that time and
        ``err.__cause__`` the ``ValueError`` saying which value); ``err.result`` is the
        partial :class:`Result`.
    auv.ScenarioError
        For an invalid scenario.
    ValueError
        For an invalid override (``rtol <= 0``, `t_eval` outside the time span, ...).
    KeyboardInterrupt
        On Ctrl-C, which stops the run within milliseconds even while the GIL is released
        (and a run whose step size has collapsed delivers no sample); ``err.result`` is the
        partial :class:`Result`.

    See Also
    --------
    simulate_many : many runs in parallel.
    make_scenario : a scenario from Python objects.

    Examples
    --------
    >>> import auv
    >>> r = auv.simulate(auv.Scenario.builtin("book-4.3"))
    >>> r.q.shape, r.success
    ((1001, 6), True)
    >>> bool(abs(r.x_error[-1]).max() < 1e-3)
    True
    """
    if scenario is None:
        if reference is not None and not hasattr(reference, "to_dict"):
            placeholder = {"kind": "sinusoid", "amplitude": 0.0, "omega": 1.0}
            scenario = make_scenario(reference=placeholder, **parts)
        else:
            scenario = make_scenario(reference=reference, **parts)
            reference = None
    elif parts:
        raise TypeError(
            "simulate() got unexpected keyword arguments with a scenario: "
            + ", ".join(sorted(parts))
        )
    sc = _as_scenario(scenario)
    if reference is not None and hasattr(reference, "to_dict"):
        spec = sc.to_dict()
        spec["reference"] = reference.to_dict()
        sc = Scenario.from_dict(spec)
        reference = None
    return _auv.simulate(
        sc,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        reference=reference,
        ignore_errors=ignore_errors,
    )


def _simulate_task(
    scenario: ScenarioLike, rtol: float | None, atol: float | None, t_eval: Any
) -> Result | BaseException:
    """One run of :func:`simulate_many` on an executor (module-level: picklable)."""
    try:
        return simulate(scenario, rtol=rtol, atol=atol, t_eval=t_eval)
    except Exception as e:  # noqa: BLE001 - the exception is the slot's value
        return e


def simulate_many(
    scenarios: Iterable[ScenarioLike],
    *,
    threads: int | None = None,
    executor: Any = None,
    rtol: float | None = None,
    atol: float | None = None,
    t_eval: npt.ArrayLike | None = None,
) -> list[Result | BaseException]:
    """Run many scenarios (a sweep of chapter 4's closed loops, eqs. 4.11-4.45) in parallel.

    Parameters
    ----------
    scenarios : iterable of Scenario, dict or path
        The runs (a list or a generator).
    threads : int, optional
        Number of Rust threads (default: the machine's parallelism). Ignored with `executor`.
    executor : concurrent.futures.Executor-like, optional
        Anything with ``submit(fn, *args)`` returning futures with ``result()``:
        ``concurrent.futures.ThreadPoolExecutor``/``ProcessPoolExecutor`` or a
        ``dask.distributed.Client`` (scenarios are pickled through their TOML text).
    rtol : float, optional
        Relative tolerance for every run (see :func:`simulate`).
    atol : float, optional
        Absolute tolerance for every run.
    t_eval : array_like, optional
        Output times for every run.

    Returns
    -------
    results : list of Result or exception
        In input order; a run that failed has its exception (e.g. a
        :class:`auv.SingularityError` with ``.result``) in its slot instead of raising.

    Raises
    ------
    ValueError
        For ``threads < 1``.
    TypeError
        When `scenarios` is not iterable.
    KeyboardInterrupt
        On Ctrl-C, within milliseconds (in Rust; with an executor, as the executor does):
        the runs in progress end as interrupted and no other starts; ``err.results`` is the
        list so far, ``None`` for the runs not started.

    See Also
    --------
    simulate : one run.

    Examples
    --------
    >>> import auv
    >>> base = auv.Scenario.builtin("book-4.3").to_dict()
    >>> sweep = [dict(base, controller={"kind": "approximate-linearization",
    ...                                 "poles": [p] * 6}) for p in (-1.0, -2.0, -3.0)]
    >>> [r.success for r in auv.simulate_many(sweep, threads=3)]
    [True, True, True]
    """
    items = list(scenarios)
    if executor is not None:
        futures = [executor.submit(_simulate_task, s, rtol, atol, t_eval) for s in items]
        out: list[Result | BaseException] = []
        for f in futures:
            try:
                out.append(f.result())
            except Exception as e:  # noqa: BLE001 - the exception is the slot's value
                out.append(e)
        return out
    if threads is not None and threads < 1:
        raise ValueError(f"threads must be at least 1, got {threads}")
    parsed: list[Scenario | BaseException] = []
    for s in items:
        try:
            parsed.append(_as_scenario(s))
        except Exception as e:  # noqa: BLE001 - the exception is the slot's value
            parsed.append(e)
    good = [s for s in parsed if isinstance(s, Scenario)]
    ran = iter(_auv.simulate_many(good, threads=threads, rtol=rtol, atol=atol, t_eval=t_eval))
    return [next(ran) if isinstance(s, Scenario) else s for s in parsed]


def _monte_carlo_task(
    scenario: Scenario, study: dict[str, Any], start: int, end: int
) -> MonteCarloResult:
    """Runs ``start`` to ``end`` of a study, on an executor (module-level: picklable)."""
    return _auv.monte_carlo(scenario, part=(start, end), **study)


def monte_carlo(
    scenario: ScenarioLike,
    *,
    runs: int = 100,
    seed: int = 0,
    initial_spread: npt.ArrayLike | None = None,
    mass_spread: float = 0.0,
    hydrodynamics_spread: float = 0.0,
    reseed_disturbances: bool = True,
    threads: int | None = None,
    executor: Any = None,
    chunk_size: int | None = None,
) -> MonteCarloResult:
    """Run a Monte Carlo study: `runs` perturbed copies of `scenario`, in parallel in Rust.

    Run ``i`` perturbs the initial configuration q0 uniformly within ``±initial_spread``, the
    reduced model's inertia (chapter 5, eq. 5.12) as ``M -> D M D`` with
    ``D = diag(sqrt(1 + d_i))``, ``d_i`` uniform in ``±mass_spread``, on the REMUS 100 model
    (``[model] kind = "remus100"``) the plant's ``added_mass_scale`` and ``damping_scale`` by
    independent factors uniform in ``1 ± hydrodynamics_spread`` (the inner velocity loop keeps
    the nominal model), and reseeds every band-limited random disturbance; the random numbers
    are a pure function of ``(seed, i)``, so the result does not depend on `threads`. Compare a
    robust design with its nominal controller under the same perturbations with
    ``monte_carlo(s.nominal(), ...)``.

    Parameters
    ----------
    scenario : Scenario, dict or path
        The base scenario.
    runs : int
        Number of runs (>= 1).
    seed : int
        Seed of the study (0 <= seed < 2**64).
    initial_spread : array_like of 6 floats, optional
        Half-widths for ``[x, y, z, roll, pitch, yaw]`` (m, rad); default no perturbation.
    mass_spread : float
        Relative half-width of the inertia perturbation, in [0, 1).
    hydrodynamics_spread : float
        Relative half-width of the REMUS 100 added-mass and damping perturbation, in [0, 1)
        (0.2: each factor in [0.8, 1.2]); nonzero needs a ``remus100`` scenario.
    reseed_disturbances : bool
        Give each run new random-disturbance seeds (default True).
    threads : int, optional
        Worker threads (default: one per core; with `executor`, per task, default 1).
    executor : concurrent.futures.Executor-like, optional
        Anything with ``submit(fn, *args)`` returning futures with ``result()``: a
        ``concurrent.futures`` pool or a ``dask.distributed.Client``. The study is split
        into tasks of `chunk_size` runs; run ``i`` is perturbed from ``(seed, i)`` exactly as
        locally, so the result is the same, bit for bit.
    chunk_size : int, optional
        Runs per task with `executor` (default: the runs split into at most 64 tasks).

    Returns
    -------
    MonteCarloResult
        Per-run arrays ``final_error``, ``max_error``, ``integral_squared_error``,
        ``control_effort`` (of ``q - q_d`` and of the body inputs), ``q0``, ``t_end``,
        ``nfev``, ``failed``, the exceptions in ``errors``, and ``summary()``.

    Raises
    ------
    ValueError
        For invalid study parameters (a nonzero `hydrodynamics_spread` on a scenario that is
        not on the REMUS 100 model included). A failing run never raises: its exception is in
        ``errors``.
    KeyboardInterrupt
        On Ctrl-C, within milliseconds: ``err.result`` is the study so far (the runs cut short
        or not started have the interruption in ``errors``).

    See Also
    --------
    simulate_many : many runs of given scenarios, with their trajectories.

    Examples
    --------
    >>> import auv
    >>> s = auv.Scenario.builtin("book-6.1-tracking-redesign")
    >>> r = auv.monte_carlo(s, runs=4, initial_spread=[0.1] * 3 + [0.02] * 3)
    >>> r.final_error.shape
    (4,)
    """
    spread = None
    if initial_spread is not None:
        a = np.asarray(initial_spread, dtype=np.float64)
        if a.shape != (6,):
            raise ValueError(f"initial_spread must have shape (6,), got {a.shape}")
        spread = [float(x) for x in a]
    study: dict[str, Any] = {
        "runs": runs,
        "seed": seed,
        "initial_spread": spread,
        "mass_spread": mass_spread,
        "hydrodynamics_spread": hydrodynamics_spread,
        "reseed_disturbances": reseed_disturbances,
        "threads": threads,
    }
    base = _as_scenario(scenario)
    if executor is None:
        return _auv.monte_carlo(base, **study)
    if chunk_size is None:
        chunk_size = max(1, -(-runs // 64))
    elif chunk_size < 1:
        raise ValueError(f"chunk_size must be at least 1, got {chunk_size}")
    study["threads"] = 1 if threads is None else threads
    _auv.monte_carlo(base, part=(0, 0), **study)  # the study's parameters, checked here
    futures = [
        executor.submit(_monte_carlo_task, base, study, start, min(start + chunk_size, runs))
        for start in range(0, runs, chunk_size)
    ]
    return MonteCarloResult._concat([f.result() for f in futures])
