"""auv.control: the flat system of §4.2 in python-control, planned with flatsys and tracked
with dynamic feedback linearization (§4.4) on the nonlinear kinematics."""

from __future__ import annotations

import auv
import auv.control as ac
import numpy as np
import pytest

control = pytest.importorskip("control")
fs = pytest.importorskip("control.flatsys")

T = 10.0


def lane_and_depth_change() -> tuple[object, np.ndarray, np.ndarray]:
    """Cruising at 1 m/s, 10 m ahead, 2 m to starboard and 1 m deeper in 10 s."""
    sys = ac.flat_system()
    x0, u0 = ac.flat_state([0, 0, 2, 0, 0, 0], [1, 0, 0, 0])
    xf, uf = ac.flat_state([10, 2, 3, 0, 0, 0], [1, 0, 0, 0])
    plan = fs.point_to_point(sys, T, x0, u0, xf, uf, basis=fs.BezierFamily(6, T))
    return plan, x0, xf


def test_the_flat_system_has_the_extended_chained_dimensions() -> None:
    sys = ac.flat_system()
    assert (sys.nstates, sys.ninputs, sys.noutputs) == (8, 4, 4)
    assert isinstance(sys, fs.FlatSystem)


def test_forward_and_reverse_are_inverse() -> None:
    rng = np.random.default_rng(7)
    sys = ac.flat_system()
    for _ in range(50):
        x = rng.uniform(-2, 2, 8)
        x[6] = rng.choice([-1, 1]) * rng.uniform(0.2, 2)  # u1 = ẋ away from 0
        u = rng.uniform(-2, 2, 4)
        flags = sys.forward(x, u)
        assert [len(f) for f in flags] == [3, 3, 3, 3]
        x2, u2 = sys.reverse(flags)
        np.testing.assert_allclose(x2, x, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(u2, u, rtol=1e-12, atol=1e-12)


def test_the_reverse_map_reports_the_stopped_singularity() -> None:
    sys = ac.flat_system()
    zero_speed = [np.array([0.0, 0.0, 0.0])] * 4
    with pytest.raises(auv.SingularityError) as e:
        sys.reverse(zero_speed)
    assert e.value.kind == "stopped_reference"


def test_the_update_function_is_the_derivative_of_the_flat_outputs() -> None:
    # Simulating the system with the planned inputs reproduces the planned states (to the
    # error of the linear interpolation of the inputs between the points, O(dt²)).
    plan, x0, xf = lane_and_depth_change()
    ts = np.linspace(0.0, T, 1001)
    xs, us = plan.eval(ts)
    resp = control.input_output_response(
        ac.flat_system(), ts, us, x0, solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-12}
    )
    np.testing.assert_allclose(resp.states, xs, atol=5e-5)


def test_a_plan_from_python_control_is_tracked_by_dynamic_feedback_linearization() -> None:
    plan, x0, xf = lane_and_depth_change()
    xs, us = plan.eval([0.0, T])
    np.testing.assert_allclose(xs[:, 0], x0, atol=1e-12)
    np.testing.assert_allclose(xs[:, 1], xf, atol=1e-12)
    d = auv.Scenario.builtin("book-4.4").to_dict()
    d["time"]["end"] = T
    d["initial"] = {"q": [0.3, -0.2, 2.2, 0.0, 0.05, 0.1]}  # off the plan
    r = auv.simulate(d, reference=ac.flat_reference(plan))
    assert r.success
    assert np.linalg.norm(r.q_error[0]) > 0.3
    np.testing.assert_allclose(r.q_ref[-1], [10, 2, 3, 0, 0, 0], atol=1e-9)
    assert np.linalg.norm(r.q_error[-1]) < 1e-6


def test_flat_state_of_a_cruising_vehicle() -> None:
    state, inputs = ac.flat_state([1, 2, 3, 0, 0, 0.3], [1.5, 0, 0, 0])
    np.testing.assert_allclose(state[:6], auv.transforms.to_chained([1, 2, 3, 0, 0, 0.3]))
    assert state[6] == pytest.approx(1.5 * np.cos(0.3))  # u1 = ẋ
    np.testing.assert_allclose(inputs, 0.0, atol=1e-15)
