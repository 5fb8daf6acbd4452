"""Results as pandas DataFrames, their columns named as in the MCAP recording.

A column of :meth:`auv.Result.to_pandas` has the name of the same quantity in the recording's
``/auv/state`` channel (``q.x``, ``error.chained.x3``, ``dynamics.nu.u``; arrays by index,
``zeta.0``), as ``auv export`` writes them to CSV, and with the same units. Runs with
actuators add the ``/auv/actuators`` channel's columns under ``actuators.`` (``actuators.
shaft_rpm``, ``actuators.fins_deg.upper_rudder``, in rpm and degrees as recorded), and
line-of-sight runs the ``/auv/guidance`` channel's under ``guidance.`` (``guidance.cross_track``)
in place of the chained and error columns they do not have.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

    from auv._auv import MonteCarloResult, Result

Q = ["x", "y", "z", "roll", "pitch", "yaw"]
V = ["v_x", "omega_x", "omega_y", "omega_z"]
X = [f"x{i}" for i in range(1, 7)]
U = [f"u{i}" for i in range(1, 5)]
NU = ["u", "v", "w", "p", "q", "r"]
TAU = ["x", "y", "z", "k", "m", "n"]
ACTUATED = ["x", "k", "m", "n"]
FINS = ["upper_rudder", "lower_rudder", "port_stern_plane", "starboard_stern_plane"]


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas needs pandas: pip install 'auv[pandas]' (or pandas)") from e
    return pd


def _named(columns: dict[str, np.ndarray], prefix: str, names: list[str], a: Any) -> None:
    a = np.asarray(a)
    for i, name in enumerate(names):
        columns[f"{prefix}.{name}"] = a[:, i]


def result_frame(r: Result) -> pd.DataFrame:
    """The DataFrame of :meth:`auv.Result.to_pandas`."""
    pd = _pandas()
    c: dict[str, np.ndarray] = {}
    _named(c, "q", Q, r.q)
    _named(c, "v", V, r.v)
    if r.x is not None and r.u is not None:  # a line-of-sight run has no chained form
        _named(c, "x", X, r.x)
        _named(c, "u", U, r.u)
    zeta = np.asarray(r.zeta)
    _named(c, "zeta", [str(i) for i in range(zeta.shape[1])], zeta)
    if r.tracking:
        _named(c, "reference.q", Q, r.q_ref)
        _named(c, "reference.v", V, r.v_ref)
        _named(c, "reference.x", X, r.x_ref)
        _named(c, "reference.u", U, r.u_ref)
    if r.nu is not None and r.tau is not None:
        _named(c, "dynamics.nu", NU, r.nu)
        _named(c, "dynamics.tau", TAU, r.tau)
        c["dynamics.sideslip"] = np.asarray(r.sideslip)
        c["dynamics.angle_of_attack"] = np.asarray(r.angle_of_attack)
    if r.q_error is not None and r.x_error is not None:
        q_error = np.asarray(r.q_error)
        _named(c, "error", Q, q_error)
        c["error.position"] = np.linalg.norm(q_error[:, :3], axis=1)
        _named(c, "error.chained", X, r.x_error)
        c["error.chained_norm"] = np.linalg.norm(np.asarray(r.x_error), axis=1)
    if r.tracking:
        _named(c, "error.input", U, r.u_error)
    if r.track_error is not None:
        _guidance_columns(c, r)
    if r.fins is not None:
        _actuator_columns(c, r)
    return pd.DataFrame(c, index=pd.Index(np.asarray(r.t), name="t"))


def _guidance_columns(c: dict[str, np.ndarray], r: Result) -> None:
    """The ``/auv/guidance`` channel's columns, under ``guidance.``."""
    assert r.path_s is not None and r.segment is not None and r.law_states is not None
    c["guidance.s"] = np.asarray(r.path_s)
    c["guidance.segment"] = np.asarray(r.segment)
    _named(c, "guidance", ["along_track", "cross_track", "vertical_track"], r.track_error)
    c["guidance.heading_deg"] = np.degrees(np.asarray(r.heading_d))
    c["guidance.pitch_deg"] = np.degrees(np.asarray(r.pitch_d))
    states = np.asarray(r.law_states)
    c["guidance.horizontal_state"] = states[:, 0]
    c["guidance.vertical_state"] = states[:, 1]
    if r.altitude is not None:
        c["guidance.altitude"] = np.asarray(r.altitude)


def _actuator_columns(c: dict[str, np.ndarray], r: Result) -> None:
    assert r.shaft_speed is not None and r.shaft_speed_command is not None
    assert r.fin_commands is not None and r.saturation is not None
    c["actuators.shaft_rpm"] = 60.0 * np.asarray(r.shaft_speed)
    c["actuators.shaft_command_rpm"] = 60.0 * np.asarray(r.shaft_speed_command)
    _named(c, "actuators.fins_deg", FINS, np.degrees(r.fins))
    _named(c, "actuators.fin_commands_deg", FINS, np.degrees(r.fin_commands))
    _named(c, "actuators.tau_wanted", ACTUATED, r.tau_wanted)
    _named(c, "actuators.tau_achieved", ACTUATED, r.tau_achieved)
    c["actuators.saturated"] = np.asarray(r.saturated)
    saturation = np.asarray(r.saturation)
    c["actuators.saturation.shaft"] = saturation[:, 0]
    _named(c, "actuators.saturation.fin_angle", FINS, saturation[:, 1:5])
    _named(c, "actuators.saturation.fin_rate", FINS, saturation[:, 5:9])


def monte_carlo_frame(m: MonteCarloResult) -> pd.DataFrame:
    """The DataFrame of :meth:`auv.MonteCarloResult.to_pandas`: one row per run, the columns
    of ``auv monte-carlo --csv``."""
    pd = _pandas()
    q0 = np.asarray(m.q0)
    c: dict[str, Any] = {f"{name}0": q0[:, i] for i, name in enumerate(Q)}
    c["added_mass_scale"] = np.asarray(m.added_mass_scale)
    c["damping_scale"] = np.asarray(m.damping_scale)
    for name in ["final_error", "max_error", "integral_squared_error", "control_effort", "t_end",
                 "nfev"]:  # fmt: skip
        c[name] = np.asarray(getattr(m, name))
    c["failure"] = [None if e is None else str(e) for e in m.errors]
    return pd.DataFrame(c, index=pd.RangeIndex(len(m), name="run"))
