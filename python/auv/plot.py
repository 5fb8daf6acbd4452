"""The book's figures (Wadoo & Kachroo, chapter 4, Figures 4.1-4.34) from a :class:`auv.Result`.

One function per figure family; each returns the :class:`matplotlib.figure.Figure` (draw more
on its axes, or ``fig.savefig(...)``). matplotlib is imported when a function is first
called, so ``import auv`` does not need it (install it with ``pip install auv[plot]``).

=============================  =========================================================
function                       figure family
=============================  =========================================================
:func:`chained_errors`         chained-form errors ``x − x_d`` (eq. 4.10)
:func:`chained_inputs`         chained inputs ``u1 … u4`` (eq. 3.25)
:func:`chained_states`         actual vs desired chained variables ``x``, ``x_d`` (eq. 4.2)
:func:`chained_inputs_desired` actual vs desired chained inputs ``u``, ``u_d`` (eq. 4.3)
:func:`pose_errors`            position and attitude errors ``q − q_d``
:func:`position`               actual vs desired ``x, y, z``
:func:`attitude`               actual vs desired ``ψ, θ, φ``
:func:`body_inputs`            body inputs ``v1 … v4`` (eq. 3.25 inverted)
:func:`path_3d`                3-D path, actual vs reference
=============================  =========================================================

For a point stabilizer (§4.5) the "desired" curves are the origin and are not drawn.

On the actuated REMUS 100 (``[model.actuators]``), :func:`actuators` draws the propeller and
fins: shaft speed, rudder and stern-plane angles with their commands, and the wanted against
the achieved force, with the saturated stretches shaded.

Comparisons of several runs (chapter 6): :func:`error_comparison` (the error norm of runs
against time, e.g. a robust design and its nominal controller) and :func:`monte_carlo_errors`
(the distribution of the final errors of Monte Carlo studies).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from auv._auv import MonteCarloResult, Result

__all__ = [
    "FIGURES",
    "actuators",
    "attitude",
    "body_inputs",
    "chained_errors",
    "chained_inputs",
    "chained_inputs_desired",
    "chained_states",
    "error_comparison",
    "figures",
    "monte_carlo_errors",
    "of_result",
    "path_3d",
    "pose_errors",
    "position",
    "track_errors",
]

CHAINED = ["$x_1$", "$x_2$", "$x_3$", "$x_4$", "$x_5$", "$x_6$"]
INPUTS = ["$u_1$", "$u_2$", "$u_3$", "$u_4$"]
BODY = ["$v_1$ (surge, m/s)", "$v_2$ (roll rate, rad/s)", "$v_3$ (pitch rate, rad/s)",
        "$v_4$ (yaw rate, rad/s)"]  # fmt: skip
POSE = ["$x$ (m)", "$y$ (m)", "$z$ (m)", r"$\phi$ (rad)", r"$\theta$ (rad)", r"$\psi$ (rad)"]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "auv.plot needs matplotlib: pip install 'auv[plot]' (or matplotlib)"
        ) from e
    return plt


def _grid(
    t: np.ndarray,
    actual: np.ndarray,
    labels: Sequence[str],
    title: str,
    desired: np.ndarray | None = None,
    ncols: int = 2,
) -> Figure:
    plt = _pyplot()
    n = actual.shape[1]
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(5.0 * ncols, 2.2 * nrows + 0.8), sharex=True, squeeze=False
    )
    for i, ax in enumerate(axes.flat):
        if i >= n:
            ax.set_visible(False)
            continue
        ax.plot(t, actual[:, i], color="C0", lw=1.4, label="actual")
        if desired is not None:
            ax.plot(t, desired[:, i], color="C3", lw=1.2, ls="--", label="desired")
        ax.set_ylabel(labels[i])
        ax.grid(True, alpha=0.3)
        _floor_range(ax, actual[:, i], None if desired is None else desired[:, i])
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    if desired is not None:
        axes.flat[0].legend(loc="best", fontsize="small")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def _floor_range(ax: Any, *series: np.ndarray | None) -> None:
    """Keep rounding noise (a curve flat to ~1e-7) from filling a panel."""
    values = np.concatenate([np.ravel(s) for s in series if s is not None])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return
    lo, hi = float(values.min()), float(values.max())
    if hi - lo < 1e-3:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.05, mid + 0.05)


def _name(result: Result) -> str:
    return f" — {result.name}" if result.name else ""


def chained_errors(result: Result) -> Figure:
    """Chained-form tracking errors ``x_i − x_di`` against time (eq. 4.10).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Six panels, one per chained coordinate.

    Examples
    --------
    >>> import auv, auv.plot
    >>> fig = auv.plot.chained_errors(auv.simulate(auv.Scenario.builtin("book-4.3")))
    >>> len(fig.axes)
    6
    """
    return _grid(result.t, result.x_error, [f"{c} error" for c in CHAINED],
                 "Chained-form errors" + _name(result))  # fmt: skip


def chained_inputs(result: Result) -> Figure:
    """Chained inputs ``u1 … u4`` against time (eq. 3.25).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Four panels.
    """
    return _grid(result.t, result.u, INPUTS, "Chained inputs" + _name(result))


def chained_states(result: Result) -> Figure:
    """Actual and desired chained variables ``x`` and ``x_d`` (eq. 4.2).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Six panels, actual (solid) and desired (dashed, tracking runs only).
    """
    desired = result.x_ref if result.tracking else None
    title = "Chained variables, actual vs desired" if result.tracking else "Chained variables"
    return _grid(result.t, result.x, CHAINED, title + _name(result), desired)


def chained_inputs_desired(result: Result) -> Figure:
    """Actual and desired chained inputs ``u`` and ``u_d`` (eq. 4.3).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Four panels.
    """
    desired = result.u_ref if result.tracking else None
    return _grid(result.t, result.u, INPUTS,
                 "Chained inputs, actual vs desired" + _name(result), desired)  # fmt: skip


def pose_errors(result: Result) -> Figure:
    """Position errors ``x − x_d, y − y_d, z − z_d`` and attitude errors (angles wrapped).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Six panels: position (left column) and attitude (right column).
    """
    order = [0, 3, 1, 4, 2, 5]
    labels = [f"{POSE[i]} error" for i in order]
    return _grid(result.t, result.q_error[:, order], labels,
                 "Position and attitude errors" + _name(result))  # fmt: skip


def position(result: Result) -> Figure:
    """Actual and desired position ``x, y, z``.

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Three panels.
    """
    desired = result.q_ref[:, :3] if result.tracking else None
    return _grid(result.t, result.q[:, :3], POSE[:3],
                 "Position, actual vs desired" + _name(result), desired, ncols=1)  # fmt: skip


def attitude(result: Result) -> Figure:
    """Actual and desired attitude ``ψ, θ, φ``.

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Three panels (yaw, pitch, roll).
    """
    order = [5, 4, 3]
    desired = result.q_ref[:, order] if result.tracking else None
    return _grid(result.t, result.q[:, order], [POSE[i] for i in order],
                 "Attitude, actual vs desired" + _name(result), desired, ncols=1)  # fmt: skip


def body_inputs(result: Result) -> Figure:
    """Body inputs ``v1 … v4`` = surge speed and roll, pitch, yaw rates (eq. 3.25 inverted).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Four panels, with the reference inputs ``v_d`` (eq. 4.5) dashed for tracking runs.
    """
    desired = result.v_ref if result.tracking else None
    return _grid(result.t, result.v, BODY, "Body inputs" + _name(result), desired)


def path_3d(result: Result) -> Figure:
    """The vehicle's 3-D path and the reference path (z down, as in North-East-Down).

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.

    Returns
    -------
    figure : matplotlib.figure.Figure
        One 3-D axes.
    """
    plt = _pyplot()
    fig = plt.figure(figsize=(7.0, 6.0))
    ax = fig.add_subplot(projection="3d")
    q = result.q
    ax.plot(q[:, 0], q[:, 1], q[:, 2], color="C0", lw=1.6, label="actual")
    ax.scatter(*q[0, :3], color="C0", marker="o", label="start")
    if result.tracking:
        r = result.q_ref
        ax.plot(r[:, 0], r[:, 1], r[:, 2], color="C3", lw=1.2, ls="--", label="reference")
    elif result.track_error is None:
        ax.scatter(0.0, 0.0, 0.0, color="C3", marker="x", s=60, label="target (origin)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m, down)")
    ax.invert_zaxis()
    ax.legend(loc="upper left", fontsize="small")
    ax.set_title("Path" + _name(result))
    fig.tight_layout()
    return fig


def track_errors(result: Result) -> Figure:
    """The track errors of a line-of-sight run against time, with the active leg.

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate` with ``[controller] kind = "line-of-sight"``.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Four panels: along-track, cross-track and vertical-track errors (m), and the index of
        the active segment of the path.

    Raises
    ------
    ValueError
        For a run that is not a line-of-sight one.
    """
    if result.track_error is None or result.segment is None:
        raise ValueError("track_errors needs a line-of-sight run ([controller] kind = "
                         '"line-of-sight"); this run has no path')  # fmt: skip
    values = np.column_stack([np.asarray(result.track_error), np.asarray(result.segment)])
    labels = ["along track (m)", "cross track (m)", "vertical track (m)", "active segment"]
    return _grid(result.t, values, labels, "Track errors" + _name(result), ncols=1)


# The figures of a line-of-sight run, which has no chained form and no reference.
GUIDED_FIGURES = ["position", "attitude", "body_inputs", "path_3d", "track_errors"]

FIGURES = {
    "chained_errors": chained_errors,
    "chained_inputs": chained_inputs,
    "chained_states": chained_states,
    "chained_inputs_desired": chained_inputs_desired,
    "pose_errors": pose_errors,
    "position": position,
    "attitude": attitude,
    "body_inputs": body_inputs,
    "path_3d": path_3d,
}


def figures(result: Result, names: Sequence[str] | None = None) -> dict[str, Figure]:
    """Several figures of one run at once.

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.
    names : sequence of str, optional
        Keys of :data:`FIGURES` (default: all).

    Returns
    -------
    figures : dict of str to matplotlib.figure.Figure
        In the order of `names`.
    """
    chosen = list(FIGURES) if names is None else list(names)
    return {n: FIGURES[n](result) for n in chosen}


def _saturated_spans(t: np.ndarray, saturated: np.ndarray) -> list[tuple[float, float]]:
    """The time intervals that start at a saturated sample, merged into spans."""
    spans: list[tuple[float, float]] = []
    for i in np.flatnonzero(saturated[:-1]):
        t0, t1 = float(t[i]), float(t[i + 1])
        if spans and spans[-1][1] == t0:
            spans[-1] = (spans[-1][0], t1)
        else:
            spans.append((t0, t1))
    return spans


def actuators(result: Result) -> Figure:
    """The propeller and fins of an actuated run: what they did and what was asked of them.

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate` of a scenario with ``[model.actuators]``.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Six panels: shaft speed (rpm), rudder and stern-plane angles (degrees), each with its
        command dashed, and the wanted (dashed) against the achieved surge force ``X`` and
        pitch and yaw moments ``M``, ``N``. The stretches where any actuator is at a limit
        are shaded.

    Raises
    ------
    ValueError
        If the run has no actuators.
    """
    if result.fins is None or result.saturated is None:
        raise ValueError(
            "auv.plot.actuators needs a run with actuators ([model.actuators] in a "
            f"remus100 scenario); {result.name or 'this run'} has none"
        )
    assert result.shaft_speed is not None and result.shaft_speed_command is not None
    assert result.fin_commands is not None
    assert result.tau_wanted is not None and result.tau_achieved is not None
    plt = _pyplot()
    t = result.t
    fig, axes = plt.subplots(3, 2, figsize=(10.0, 7.4), sharex=True)
    deg = np.degrees
    panels = [
        (axes[0, 0], "shaft (rpm)", [(60 * result.shaft_speed, 60 * result.shaft_speed_command,
                                      "shaft")]),
        (axes[1, 0], "rudders (deg)", [(deg(result.fins[:, i]), deg(result.fin_commands[:, i]),
                                        name) for i, name in ((0, "upper"), (1, "lower"))]),
        (axes[2, 0], "stern planes (deg)",
         [(deg(result.fins[:, i]), deg(result.fin_commands[:, i]), name)
          for i, name in ((2, "port"), (3, "starboard"))]),
        (axes[0, 1], "$X$ (N)", [(result.tau_achieved[:, 0], result.tau_wanted[:, 0], "X")]),
        (axes[1, 1], "$N$ (N m)", [(result.tau_achieved[:, 3], result.tau_wanted[:, 3], "N")]),
        (axes[2, 1], "$M$ (N m)", [(result.tau_achieved[:, 2], result.tau_wanted[:, 2], "M")]),
    ]  # fmt: skip
    spans = _saturated_spans(t, result.saturated)
    for k, (ax, label, curves) in enumerate(panels):
        for j, (actual, asked, name) in enumerate(curves):
            color = f"C{j}"
            ax.plot(t, actual, color=color, lw=1.4, label=name)
            ax.plot(t, asked, color=color, lw=1.0, ls="--")
        for t0, t1 in spans:
            ax.axvspan(t0, t1, color="C3", alpha=0.12, lw=0)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if len(curves) > 1:
            ax.legend(loc="best", fontsize="small")
        if k in (2, 5):
            ax.set_xlabel("time (s)")
    axes[0, 1].set_title("achieved (solid) and wanted (dashed)", fontsize="medium")
    axes[0, 0].set_title("applied (solid) and commanded (dashed)", fontsize="medium")
    saturated = result.time_saturated or 0.0
    fig.suptitle(f"Actuators{_name(result)} — at a limit {saturated:.1f} s (shaded)")
    fig.tight_layout()
    return fig


def of_result(
    result: Result, names: str | Sequence[str] | None = None
) -> Figure | dict[str, Figure]:
    """What :meth:`auv.Result.plot` draws: one figure by name, or a dict of them.

    Parameters
    ----------
    result : auv.Result
        A run of :func:`auv.simulate`.
    names : str or sequence of str, optional
        A key of :data:`FIGURES`, ``"actuators"`` or ``"track_errors"`` for one figure; several
        for a dict; by default all of :data:`FIGURES` (for a line-of-sight run, which has no
        chained form: ``position``, ``attitude``, ``body_inputs``, ``path_3d`` and
        ``track_errors``), and ``"actuators"`` for an actuated run.

    Returns
    -------
    figure : matplotlib.figure.Figure or dict of str to matplotlib.figure.Figure

    Raises
    ------
    KeyError
        For a name that is not a figure.
    """
    drawers: dict[str, Any] = {**FIGURES, "actuators": actuators, "track_errors": track_errors}
    if isinstance(names, str):
        if names not in drawers:
            raise KeyError(f"no figure {names!r}; the figures are {sorted(drawers)}")
        return drawers[names](result)
    if names is None:
        base = GUIDED_FIGURES if result.track_error is not None else list(FIGURES)
        names = [*base, *(["actuators"] if result.fins is not None else [])]
    unknown = [n for n in names if n not in drawers]
    if unknown:
        raise KeyError(f"no figure {unknown[0]!r}; the figures are {sorted(drawers)}")
    return {n: drawers[n](result) for n in names}


def error_comparison(results: Mapping[str, Result], title: str = "") -> Figure:
    """The configuration error ``‖q − q_d‖`` (angles wrapped) of several runs against time.

    For a point stabilizer ``q_d = 0``. Used to compare a robust design with its nominal
    controller under the same uncertainty (chapter 6).

    Parameters
    ----------
    results : mapping of str to auv.Result
        The runs, by label.
    title : str, optional
        The figure title.

    Returns
    -------
    figure : matplotlib.figure.Figure
        One semi-log panel.

    Examples
    --------
    >>> import auv, auv.plot
    >>> s = auv.Scenario.builtin("book-6.1-tracking-redesign")
    >>> runs = {"robust": auv.simulate(s), "nominal": auv.simulate(s.nominal())}
    >>> len(auv.plot.error_comparison(runs).axes[0].lines)
    2
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    for label, r in results.items():
        e = np.linalg.norm(r.q_error, axis=1)
        ax.semilogy(r.t, np.maximum(e, 1e-12), label=label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\|q - q_d\|$")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title(title or "Configuration error")
    return fig


def monte_carlo_errors(studies: Mapping[str, MonteCarloResult], title: str = "") -> Figure:
    """Histograms of the final errors of Monte Carlo studies (failed runs left out).

    Parameters
    ----------
    studies : mapping of str to auv.MonteCarloResult
        The studies of :func:`auv.monte_carlo`, by label.
    title : str, optional
        The figure title.

    Returns
    -------
    figure : matplotlib.figure.Figure
        One panel, logarithmic error bins shared by all studies.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    finals = {k: v.final_error[~v.failed] for k, v in studies.items()}
    values = np.concatenate([f for f in finals.values() if f.size] or [np.array([1.0])])
    values = values[np.isfinite(values) & (values > 0)]
    lo, hi = (values.min(), values.max()) if values.size else (1e-3, 1.0)
    bins = np.geomspace(lo / 1.1, hi * 1.1, 40)
    for label, f in finals.items():
        failed = int(studies[label].failed.sum())
        extra = f", {failed} failed" if failed else ""
        ax.hist(f, bins=bins, alpha=0.6, label=f"{label} ({f.size} runs{extra})")
    ax.set_xscale("log")
    ax.set_xlabel(r"final error $\|q - q_d\|$")
    ax.set_ylabel("runs")
    ax.legend()
    ax.set_title(title or "Monte Carlo: final errors")
    return fig
