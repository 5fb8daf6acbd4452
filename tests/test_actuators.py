"""The actuator arrays of `Result` (`[model.actuators]`: the REMUS 100 driven by its propeller
and fins): shapes, limits, saturation flags and time, the achieved force against the wanted one,
pickling, None for runs without actuators, and the compensator's speed bounds."""

from __future__ import annotations

import pickle

import auv
import numpy as np
import pytest

# A weave at 1.2 m/s (turn radius 20 m) tracked by approximate linearization, through the
# propeller and fins with the REMUS 100's limits (13.6 deg, 60 deg/s, 1525 rpm).
WEAVE = """
name = "weave-al"
[model]
kind = "remus100"
trim = true
inner_gains = [1.0, 2.0, 2.0, 2.0]
[model.actuators]
[reference]
kind = "weave"
speed = 1.2
amplitude = 5.0
turn_radius = 20.0
origin = [0.0, 0.0, 5.0]
[controller]
kind = "approximate-linearization"
poles = [-0.3, -0.6, -0.6, -0.6, -0.6, -0.3]
[initial]
q = [0.0, 2.0, 6.0, 0.0, 0.0, 0.0]
[time]
start = 0.0
end = 120.0
step = 0.1
"""

FIN_MAX = np.radians(13.6)  # 0.2374 rad
SHAFT_MAX = 1525.0 / 60.0  # rev/s

ACTUATOR_ARRAYS = [
    "shaft_speed",
    "fins",
    "shaft_speed_command",
    "fin_commands",
    "tau_wanted",
    "tau_achieved",
    "saturated",
    "saturation",
]


def _weave(end: float | None = None) -> auv.Scenario:
    s = auv.Scenario.from_toml_str(WEAVE)
    if end is None:
        return s
    d = s.to_dict()
    d["time"]["end"] = end
    return auv.Scenario.from_dict(d)


def _short(name: str, end: float) -> auv.Scenario:
    d = auv.Scenario.builtin(name).to_dict()
    d["time"]["end"] = end
    return auv.Scenario.from_dict(d)


@pytest.fixture(scope="module")
def weave() -> auv.Result:
    return auv.simulate(_weave())


def test_actuator_arrays_have_their_shapes_and_types(weave: auv.Result) -> None:
    r = weave
    n = r.t.size
    assert r.success and n == 1201
    for k in ["shaft_speed", "shaft_speed_command"]:
        assert getattr(r, k).shape == (n,) and getattr(r, k).dtype == np.float64, k
    for k in ["fins", "fin_commands", "tau_wanted", "tau_achieved"]:
        assert getattr(r, k).shape == (n, 4) and getattr(r, k).dtype == np.float64, k
    assert r.saturated.shape == (n,) and r.saturated.dtype == np.bool_
    assert r.saturation.shape == (n, 9) and r.saturation.dtype == np.bool_
    for k in ACTUATOR_ARRAYS:
        assert np.isfinite(getattr(r, k)).all(), k
    assert isinstance(r.time_saturated, float)
    # the 6-DOF arrays are there too
    assert r.nu.shape == (n, 6) and r.tau.shape == (n, 6)


def test_fins_and_shaft_stay_within_their_limits(weave: auv.Result) -> None:
    r = weave
    assert np.abs(r.fins).max() <= FIN_MAX + 1e-9
    assert np.abs(r.fin_commands).max() <= FIN_MAX + 1e-9
    assert np.abs(r.shaft_speed).max() <= SHAFT_MAX + 1e-9
    assert np.abs(r.shaft_speed_command).max() <= SHAFT_MAX + 1e-9
    # the fins move: rudders and stern planes both deflect on the weave and its depth change
    assert (np.abs(r.fins).max(axis=0) > np.radians(1.0)).all()
    # passive roll: the fins work in pairs (rudders together, stern planes together)
    np.testing.assert_array_equal(r.fins[:, 0], r.fins[:, 1])
    np.testing.assert_array_equal(r.fins[:, 2], r.fins[:, 3])


def test_saturated_is_any_flag_of_saturation(weave: auv.Result) -> None:
    r = weave
    np.testing.assert_array_equal(r.saturated, r.saturation.any(axis=1))
    # this run starts 1 m off the path (and 1 m deep): the stern planes go to their limits
    # at first, and nothing saturates once the transient is over
    assert r.saturated.any()
    assert not r.saturated[r.t >= 10.0].any()
    # a fin's angle flag is set exactly where its command is at the limit +-13.6 deg
    at_limit = np.isclose(np.abs(r.fin_commands), FIN_MAX, rtol=0.0, atol=1e-9)
    np.testing.assert_array_equal(r.saturation[:, 1:5], at_limit)


def test_time_saturated_sums_the_intervals_of_saturated_samples(weave: auv.Result) -> None:
    r = weave
    expected = np.diff(r.t)[r.saturated[:-1]].sum()
    assert r.time_saturated == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert 0.0 < r.time_saturated < 10.0
    # as fine as the output grid: a grid that starts after the transient sees no saturation,
    # one whose first interval spans it counts that whole interval
    late = auv.simulate(_weave(end=30.0), t_eval=np.linspace(20.0, 30.0, 11))
    assert not late.saturated.any() and late.time_saturated == 0.0
    coarse = auv.simulate(_weave(end=30.0), t_eval=np.linspace(0.0, 30.0, 4))
    assert coarse.saturated[0] and not coarse.saturated[1:].any()
    assert coarse.time_saturated == 10.0


def test_tau_achieved_follows_tau_wanted_where_not_saturated(weave: auv.Result) -> None:
    r = weave
    m = (r.t >= 10.0) & ~r.saturated
    assert m.sum() > 1000
    wanted, achieved = r.tau_wanted[m], r.tau_achieved[m]
    # Off the limits, the allocation meets the wanted force with the actuators' commands; what
    # is achieved lags behind it through the actuators' own dynamics (shaft time constant 1 s,
    # fin servos 0.1 s): the error is close to T |d tau_wanted/dt|, and is at most 5.0 %,
    # 6.8 % and 0.9 % of max |tau_wanted| on X, M and N here. 10 % of max |wanted| bounds it
    # on each row.
    for j, row in [(0, "X"), (2, "M"), (3, "N")]:
        scale = np.abs(wanted[:, j]).max()
        assert scale > 0.0, row
        err = np.abs(achieved[:, j] - wanted[:, j]).max()
        assert err <= 0.10 * scale, (row, err, scale)


def test_actuator_arrays_pickle() -> None:
    r = auv.simulate(_weave(end=2.0))
    assert r.saturated.any()
    r2 = pickle.loads(pickle.dumps(r))
    for k in ACTUATOR_ARRAYS:
        a, b = getattr(r, k), getattr(r2, k)
        assert a.dtype == b.dtype, k
        np.testing.assert_array_equal(b, a)
    assert r2.time_saturated == r.time_saturated


@pytest.mark.parametrize("name", ["book-4.3", "remus100-4.3"])
def test_runs_without_actuators_have_none(name: str) -> None:
    r = auv.simulate(_short(name, 1.0))
    assert r.success
    for k in ACTUATOR_ARRAYS:
        assert getattr(r, k) is None, k
    assert r.time_saturated is None
    # the 6-DOF arrays are there on the REMUS 100 model without [model.actuators]
    assert (r.nu is not None) == name.startswith("remus100")
    r2 = pickle.loads(pickle.dumps(r))
    assert r2.fins is None and r2.saturated is None and r2.time_saturated is None


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("fin_angle_deg", -5.0),
        ("fin_angle_deg", float("nan")),
        ("fin_angle_deg", 90.0),
        ("fin_rate_deg_s", 0.0),
        ("fin_time_constant", float("inf")),
        ("shaft_speed_rpm", 0.0),
        ("shaft_time_constant", -1.0),
    ],
)
def test_a_bad_actuator_limit_raises_naming_its_key(key: str, value: float) -> None:
    d = _weave(1.0).to_dict()
    d["model"]["actuators"][key] = value
    with pytest.raises(auv.ScenarioError, match=f"model\\.actuators\\.{key}"):
        auv.simulate(auv.Scenario.from_dict(d))


def test_speed_bounds_hold_the_compensator_of_a_vehicle_behind() -> None:
    # 30 m behind: held at the top speed (1.57 m/s at 1525 rpm) on the actuated vehicle;
    # the book's unbounded law winds it up to several times that.
    d = auv.Scenario.builtin("remus100-actuated-4.4-turn").to_dict()
    d["initial"]["q"][0] -= 30.0
    d["time"]["end"] = 30.0
    scenario = auv.Scenario.from_dict(d)
    bounds = scenario.speed_bounds
    assert bounds is not None and 1.5 < bounds[1] < 1.6
    held = auv.simulate(scenario)
    d["controller"]["speed_bounds"] = [0.0, 1000.0]
    unbounded = auv.Scenario.from_dict(d)
    assert unbounded.speed_bounds == (0.0, 1000.0)
    assert auv.Scenario.builtin("book-4.4").speed_bounds is None
    wound = auv.simulate(unbounded)
    zeta1 = held.zeta[:, 0]
    assert abs(zeta1.max() - bounds[1]) < 1e-3
    assert np.mean(np.abs(zeta1 - zeta1.max()) < 1e-3) > 0.5  # held for most of the run
    assert wound.zeta[:, 0].max() > 3 * zeta1.max()


def test_bad_speed_bounds_raise_naming_the_parameter() -> None:
    c = auv.controllers.DynamicFeedbackLinearization(0.9, 0.2, speed_bounds=(0.5, 1.5))
    assert c.to_dict()["speed_bounds"] == [0.5, 1.5]
    for bounds in [(1.0, 0.5), (-0.1, 1.0), (0.5, float("nan")), (0.5,), ("a", 1.0)]:
        with pytest.raises(ValueError, match="speed_bounds"):
            auv.controllers.DynamicFeedbackLinearization(0.9, 0.2, speed_bounds=bounds)
