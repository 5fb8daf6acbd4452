"""auv.guidance: paths and the LOS laws from Python, against their definitions."""

from __future__ import annotations

from typing import Any

import auv
import numpy as np
import pytest

Path = auv.guidance.Path


def zigzag() -> auv.guidance.Path:
    # At one depth: where the depth's slope changes, the flight-path angle steps at a joint.
    return Path.from_waypoints(
        [[0, 0, 5], [100, 0, 5], [150, 80, 5], [60, 120, 5]], turn_radius=15.0
    )


def test_a_waypoint_path_is_arc_length_parametrized_and_smooth() -> None:
    path = zigzag()
    s = np.linspace(0.0, path.length, 4001)
    p = path.point(s)
    assert p.shape == (4001, 3)
    # |dp/ds| = 1 and the tangent is dp/ds (central differences between the samples).
    d = np.diff(p, axis=0) / np.diff(s)[:, None]
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-6)
    mid = 0.5 * (s[1:] + s[:-1])
    # (to O(ds κ) on a chord across a line-arc joint)
    np.testing.assert_allclose(d, path.tangent(mid), atol=1e-3)
    # The course has no jump (the fillets), and turns at the rate of the curvature.
    chi = np.unwrap(path.course(s))
    assert np.abs(np.diff(chi)).max() < 1e-2
    kinds = [seg["kind"] for seg in path.segments]
    assert kinds == ["line", "arc", "line", "arc", "line"]
    starts = path.segment_starts
    assert starts[0] == 0.0 and starts[-1] == pytest.approx(path.length)
    arc = 0.5 * (starts[1] + starts[2])
    assert abs(path.curvature(arc)) == pytest.approx(1 / 15.0)
    assert path.segment_at(arc) == 1


def test_track_errors_and_closest_points() -> None:
    path = zigzag()
    s = np.linspace(1.0, path.length - 1.0, 50)
    chi = path.course(s)
    starboard = np.stack([-np.sin(chi), np.cos(chi), np.zeros_like(chi)], axis=1)
    p = path.point(s) + 1.5 * starboard + [0.0, 0.0, -0.5]
    e = path.errors(s, p)
    np.testing.assert_allclose(e, np.tile([0.0, 1.5, -0.5], (50, 1)), atol=1e-9)
    np.testing.assert_allclose(path.closest(p), s, atol=1e-4)
    assert path.errors(10.0, [10.0, -2.0, 5.0]).shape == (3,)
    with pytest.raises(ValueError, match="same|shape"):
        path.errors(s, p[:3])


def test_a_survey_and_a_helix() -> None:
    survey = Path.survey([0, 0], 0.0, 200.0, 120.0, 40.0, 8.0, turn_radius=15.0)
    # 4 lines, 3 crossings of 40 m, 6 quarter turns of 15 m.
    r = 15.0
    assert survey.length == pytest.approx(4 * 200 + 3 * 40 - 6 * (2 * r - np.pi * r / 2))
    assert np.all(survey.point(np.linspace(0, survey.length, 100))[:, 2] == 8.0)
    helix = Path.helix([0.0, 0.0], 20.0, 0.0, 30.0, turns=2.0)
    assert helix.length == pytest.approx(np.hypot(2 * np.pi * 20 * 2, 30.0))
    assert helix.flight_path_angle(1.0) < 0.0  # descending
    assert "segments=13" in repr(survey)


def test_a_survey_at_an_altitude_over_a_seabed() -> None:
    seabed = {"depth": 30.0, "gradient": [0.02, 0.03]}
    survey = Path.survey([0, 0], 0.0, 200.0, 120.0, 40.0, altitude=10.0, seabed=seabed)
    # Sharp corners: every point is on the plane, 10 m above the seabed.
    p = survey.point(np.linspace(0, survey.length, 200))
    np.testing.assert_allclose(30.0 + p[:, :2] @ [0.02, 0.03] - p[:, 2], 10.0, atol=1e-9)
    with pytest.raises(ValueError, match="seabed"):
        Path.survey([0, 0], 0.0, 200.0, 120.0, 40.0, altitude=10.0)
    with pytest.raises(ValueError, match="depth, altitude"):
        Path.survey([0, 0], 0.0, 200.0, 120.0, 40.0, 8.0, altitude=10.0, seabed=seabed)
    with pytest.raises(ValueError, match="seabed.gradient"):
        Path.survey([0, 0], 0, 200, 120, 40, altitude=10, seabed={"depth": 30, "gradient": [2, 0]})
    with pytest.raises(ValueError, match="unknown key"):
        Path.survey([0, 0], 0, 200, 120, 40, altitude=10, seabed={"depth": 30, "slope": 0.1})
    with pytest.raises(ValueError, match="altitude"):
        Path.survey([0, 0], 0.0, 200.0, 120.0, 40.0, altitude=40.0, seabed=seabed)


def test_a_run_over_a_seabed_reports_the_altitude_and_stops_on_it() -> None:
    d = auv.Scenario.builtin("remus100-survey-altitude").to_dict()
    d["time"]["end"] = 100.0
    r = auv.simulate(d)
    assert r.success and r.altitude is not None and r.altitude.shape == r.t.shape
    np.testing.assert_allclose(r.altitude, 30.0 + r.q[:, :2] @ [0.02, 0.03] - r.q[:, 2])
    pytest.importorskip("pandas")
    np.testing.assert_array_equal(r.to_pandas()["guidance.altitude"], r.altitude)
    # Without a seabed there is no altitude.
    assert auv.simulate(short_survey(end=5.0)).altitude is None
    # A survey at 25 m over a flat seabed at 20 m: the vehicle, diving to it, meets the seabed.
    d["seabed"] = {"depth": 20.0}
    del d["mission"]["altitude"]
    d["mission"]["depth"] = 25.0
    with pytest.raises(auv.DomainError, match="seabed") as e:
        auv.simulate(d)
    assert e.value.quantity == "altitude"
    r = auv.simulate(d, ignore_errors=True)
    assert not r.success and "altitude" in r.message
    assert r.t.size > 0 and np.all(r.altitude > 0.0)


def test_bad_paths_raise_value_errors_naming_the_waypoint() -> None:
    with pytest.raises(ValueError, match=r"waypoints\[2\]"):
        Path.from_waypoints([[0, 0, 0], [50, 0, 0], [50, 0, 0]])
    with pytest.raises(ValueError, match=r"waypoints\[[12]\].*tighter"):
        Path.from_waypoints([[0, 0, 0], [50, 0, 0], [50, 5, 0], [100, 5, 0]], turn_radius=10.0)
    with pytest.raises(ValueError, match="turn_radius"):
        Path.from_waypoints([[0, 0, 0], [50, 0, 0]], turn_radius=-1.0)
    with pytest.raises(ValueError, match="spacing"):
        Path.survey([0, 0], 0.0, 100.0, 50.0, 0.0, 5.0)
    with pytest.raises(ValueError, match="waypoints"):
        Path.from_waypoints([[0, 0, 0], [np.nan, 0, 0]])


def test_the_los_laws_are_their_formulas() -> None:
    e = np.linspace(-20.0, 20.0, 41)
    angle, rate = auv.guidance.LineOfSight(8.0, "plain").command(0.3, e)
    np.testing.assert_allclose(angle, 0.3 - np.arctan(e / 8.0), rtol=1e-15)
    np.testing.assert_array_equal(rate, 0.0)
    ilos = auv.guidance.LineOfSight(8.0, "integral", gain=0.4)
    angle, rate = ilos.command(0.3, e, 2.0)
    v = e + 0.4 * 2.0
    np.testing.assert_allclose(angle, 0.3 - np.arctan(v / 8.0), rtol=1e-15)
    np.testing.assert_allclose(rate, 8.0 * e / (v**2 + 64.0), rtol=1e-14)
    alos = auv.guidance.LineOfSight(8.0, "adaptive", gain=0.01)
    angle, rate = alos.command(0.3, e, 0.1)
    np.testing.assert_allclose(angle, 0.3 - 0.1 - np.arctan(e / 8.0), rtol=1e-15)
    np.testing.assert_allclose(rate, 0.01 * 8.0 * e / np.hypot(8.0, e), rtol=1e-14)
    assert isinstance(ilos.command(0.0, 1.0)[0], float)
    with pytest.raises(ValueError, match="lookahead"):
        auv.guidance.LineOfSight(0.0)
    with pytest.raises(ValueError, match="sigma"):
        auv.guidance.LineOfSight(5.0, "integral", gain=-1.0)
    with pytest.raises(ValueError, match="gain"):
        auv.guidance.LineOfSight(5.0, "adaptive")
    with pytest.raises(ValueError, match="law"):
        auv.guidance.LineOfSight(5.0, "pure-pursuit")


def short_survey(law: str = "integral", end: float = 120.0) -> dict:
    d = auv.Scenario.builtin("remus100-survey-ilos").to_dict()
    d["time"]["end"] = end
    if law == "plain":
        d["controller"]["law"] = "plain"
        d["controller"].pop("gain")
    return d


@pytest.mark.parametrize("name", ["remus100-survey-ilos", "remus100-survey-los"])
def test_the_line_of_sight_built_ins_run(name: str) -> None:
    r = auv.simulate(auv.Scenario.builtin(name))
    assert r.success and r.t.size == 8001 and r.x is None
    assert (
        r.path_s[-1] > auv.guidance.Path.survey([0, 0], 0.0, 200, 120, 40, 8, turn_radius=15).length
    )


def test_waypoint_legs_switch_by_an_acceptance_radius() -> None:
    d = auv.Scenario.builtin("remus100-waypoints-ilos").to_dict()
    assert d["controller"]["acceptance_radius"] == 10.0
    r = auv.simulate(d)
    assert r.success and r.t.size == 7201
    switches = np.flatnonzero(np.diff(r.segment.astype(int)))
    np.testing.assert_array_equal(r.segment[switches + 1], [1, 2, 3])
    waypoints = np.array(d["mission"]["waypoints"])
    # At each switch the vehicle is within the radius of the waypoint ending the leg.
    dist = np.linalg.norm(r.q[switches + 1, :3] - waypoints[1:4], axis=1)
    assert np.all(dist <= 10.0 + 1.2 * 0.1 + 0.01), dist
    d["controller"]["acceptance_radius"] = 0.0
    with pytest.raises(auv.ScenarioError, match="controller.acceptance_radius"):
        auv.simulate(d)


def test_a_line_of_sight_run_from_python() -> None:
    r = auv.simulate(short_survey())
    assert r.success and not r.tracking
    n = r.t.size
    # No chained form and no reference: those columns do not exist.
    assert r.x is None and r.u is None and r.q_ref is None and r.q_error is None
    assert r.track_error.shape == (n, 3) and r.segment.shape == (n,)
    assert r.path_s.shape == r.heading_d.shape == r.pitch_d.shape == (n,)
    assert r.law_states.shape == (n, 2) and r.zeta.shape == (n, 3)
    np.testing.assert_array_equal(r.path_s, r.zeta[:, 0])
    assert np.all(np.diff(r.segment.astype(int)) >= 0)
    # The target moves along the path at about the speed.
    assert 0.8 * 1.2 * 120.0 < r.path_s[-1] < 1.2 * 1.2 * 120.0
    assert abs(r.track_error[-1, 1]) < 0.5 and r.fins is not None


def test_a_line_of_sight_run_as_data_pickled_and_recorded(tmp_path: Any) -> None:
    import pickle

    pd = pytest.importorskip("pandas")
    r = auv.simulate(short_survey(end=40.0))
    df = r.to_pandas()
    assert "guidance.cross_track" in df and "x.x1" not in df and "error.position" not in df
    np.testing.assert_array_equal(df["guidance.cross_track"], r.track_error[:, 1])
    back = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(back.track_error, r.track_error)
    assert back.x is None
    pd.testing.assert_frame_equal(back.to_pandas(), df)
    written = back.to_mcap(str(tmp_path / "los.mcap"))
    assert written["samples"] == r.t.size


def test_plain_los_keeps_the_crab_offset_that_ilos_removes() -> None:
    plain = auv.simulate(short_survey("plain", end=160.0))
    ilos = auv.simulate(short_survey(end=160.0))
    # The second half of the first line.
    late = (plain.t > 100.0) & (plain.segment == 0)
    offset = np.abs(plain.track_error[late, 1]).max()
    expected = 12.0 * np.tan(np.arcsin(0.25 / 1.2))  # the current's cross component
    assert abs(offset - expected) < 0.25 * expected
    late = (ilos.t > 100.0) & (ilos.segment == 0)
    assert np.abs(ilos.track_error[late, 1]).max() < 0.2


def test_the_figures_of_a_line_of_sight_run() -> None:
    pytest.importorskip("matplotlib").use("Agg")
    figs = auv.simulate(short_survey(end=20.0)).plot()
    assert set(figs) == {"position", "attitude", "body_inputs", "path_3d", "track_errors",
                         "actuators"}  # fmt: skip
    with pytest.raises(ValueError, match="line-of-sight"):
        auv.plot.track_errors(auv.simulate(auv.Scenario.builtin("book-4.3")))
