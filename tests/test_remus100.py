"""Scenarios on the REMUS 100 6-DOF model from Python: the 6-DOF arrays of `Result`, pickling,
and Monte Carlo with `hydrodynamics_spread`."""

from __future__ import annotations

import pickle

import auv
import numpy as np
import pytest


def _short(name: str, end: float) -> auv.Scenario:
    d = auv.Scenario.builtin(name).to_dict()
    d["time"]["end"] = end
    return auv.Scenario.from_dict(d)


@pytest.fixture(scope="module")
def remus43() -> auv.Result:
    return auv.simulate(auv.Scenario.builtin("remus100-4.3"))


def test_dynamic_arrays_have_their_shapes(remus43: auv.Result) -> None:
    r = remus43
    n = r.t.size
    assert r.success and n == 1001
    assert r.nu.shape == (n, 6) and r.tau.shape == (n, 6)
    assert r.sideslip.shape == (n,) and r.angle_of_attack.shape == (n,)
    # beta = atan2(v, u), alpha = atan2(w, u) of the body velocity
    np.testing.assert_allclose(r.sideslip, np.arctan2(r.nu[:, 1], r.nu[:, 0]))
    np.testing.assert_allclose(r.angle_of_attack, np.arctan2(r.nu[:, 2], r.nu[:, 0]))
    # sway and heave are not actuated
    assert not r.tau[:, 1:3].any()
    assert np.abs(r.tau[:, [0, 3, 4, 5]]).max() > 1.0


def test_sideslip_is_nonzero_and_v_is_the_command(remus43: auv.Result) -> None:
    r = remus43
    second_half = r.t >= 5.0
    beta = np.degrees(np.abs(r.sideslip[second_half])).max()
    assert 10.0 < beta < 25.0, beta  # ~17 deg in docs/robustness.md
    # v is the kinematic controller's command v_c, which [u, p, q, r] follow (inner loop)
    np.testing.assert_allclose(r.nu[:, [0, 3, 4, 5]], r.v, atol=1e-3)


def test_kinematic_results_have_no_dynamic_arrays() -> None:
    r = auv.simulate(_short("book-4.3", 1.0))
    assert r.nu is None and r.tau is None
    assert r.sideslip is None and r.angle_of_attack is None


def test_dynamic_arrays_pickle() -> None:
    r = auv.simulate(_short("remus100-4.4", 1.0))
    r2 = pickle.loads(pickle.dumps(r))
    for k in ["nu", "tau", "sideslip", "angle_of_attack", "q"]:
        np.testing.assert_array_equal(getattr(r2, k), getattr(r, k))
    k = pickle.loads(pickle.dumps(auv.simulate(_short("book-4.3", 1.0))))
    assert k.nu is None and k.sideslip is None


def test_model_table_round_trips_and_validates() -> None:
    s = auv.Scenario.builtin("remus100-4.3")
    d = s.to_dict()
    assert d["model"]["kind"] == "remus100" and d["model"]["set"] == "field-adjusted"
    assert auv.Scenario.from_dict(d) == s
    d["model"]["set"] = "measured"
    with pytest.raises(auv.ScenarioError) as e:
        auv.Scenario.from_dict(d)
    assert "model.set" in str(e.value)


def test_monte_carlo_hydrodynamics_spread_is_deterministic() -> None:
    s = _short("remus100-4.3", 1.0)
    # +-2 %: at +-20 % some runs of this aggressive reference diverge (docs/robustness.md)
    a = auv.monte_carlo(s, runs=4, seed=3, hydrodynamics_spread=0.02, threads=1)
    b = auv.monte_carlo(s, runs=4, seed=3, hydrodynamics_spread=0.02, threads=2)
    np.testing.assert_array_equal(a.final_error, b.final_error)
    np.testing.assert_array_equal(a.integral_squared_error, b.integral_squared_error)
    assert not a.failed.any()
    # the model error changes the runs: they differ from one another and from the nominal run
    assert np.unique(a.final_error).size == 4
    nominal = auv.monte_carlo(s, runs=1, seed=3)
    assert not np.isin(nominal.final_error, a.final_error).any()
    # the drawn plant parameters are reported per run, within the spread
    for scale in (a.added_mass_scale, a.damping_scale):
        assert scale.shape == (4,) and np.all(np.abs(scale - 1.0) <= 0.02)
        assert np.unique(scale).size == 4
    np.testing.assert_array_equal(nominal.added_mass_scale, [1.0])
    assert np.isnan(auv.monte_carlo(_short("book-4.3", 1.0), runs=1).damping_scale).all()


def test_monte_carlo_hydrodynamics_spread_is_validated() -> None:
    with pytest.raises(ValueError, match="hydrodynamics_spread"):
        auv.monte_carlo(_short("remus100-4.3", 1.0), runs=1, hydrodynamics_spread=1.0)
    with pytest.raises(ValueError, match="remus100"):
        auv.monte_carlo(_short("book-4.3", 1.0), runs=1, hydrodynamics_spread=0.2)
