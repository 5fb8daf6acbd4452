"""Chapters 5-6 from Python: backstepping, Lyapunov redesign, robust backstepping, Monte Carlo."""

from __future__ import annotations

import auv
import numpy as np
import pytest

ROBUST = [n for n in auv.scenarios() if n.startswith("book-6")]


def _tail_error(r: auv.Result) -> float:
    """Largest configuration error over the last quarter of a run."""
    n = r.t.size
    return float(np.linalg.norm(r.q_error[3 * n // 4 :], axis=1).max())


def test_chapter_5_6_scenarios_are_built_in() -> None:
    names = set(auv.scenarios())
    for n in [
        "book-5.2-backstepping",
        "book-6.1-lyapunov-redesign",
        "book-6.1-tracking-redesign",
        "book-6.2-robust-backstepping-matched",
        "book-6.2-robust-backstepping-unmatched",
        "book-6.2-robust-backstepping-both",
    ]:
        assert n in names


def test_backstepping_exposes_the_dynamic_state() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-5.2-backstepping"))
    # The compensator of backstepping is the power-form input u itself (the dynamic state).
    assert r.zeta.shape == (r.t.size, 4)
    np.testing.assert_allclose(r.zeta, r.u, atol=1e-12)
    assert not r.zeta[0].any(), "starts at rest"
    p = auv.transforms.to_power(r.x)
    assert np.linalg.norm(p[-1]) < 0.1 * np.linalg.norm(p[0])


@pytest.mark.parametrize("name", ROBUST)
def test_robust_design_beats_its_nominal_controller(name: str) -> None:
    s = auv.Scenario.builtin(name)
    nominal = s.nominal()
    assert nominal != s and nominal.name == name + "-nominal"
    d = s.to_dict()
    assert "uncertainty" in d
    robust_err = _tail_error(auv.simulate(s))
    nominal_err = _tail_error(auv.simulate(nominal))
    assert robust_err < 0.5 * nominal_err, (robust_err, nominal_err)


def test_redesign_tables_round_trip_and_validate() -> None:
    s = auv.Scenario.builtin("book-6.2-robust-backstepping-both")
    d = s.to_dict()
    assert d["controller"]["matched"]["rho"] == 2.0
    assert auv.Scenario.from_dict(d) == s
    d["controller"]["unmatched"]["kappa0"] = 1.0
    with pytest.raises(auv.ScenarioError) as e:
        auv.Scenario.from_dict(d)
    assert e.value.key == "controller.unmatched.kappa0"
    d = s.to_dict()
    d["uncertainty"]["input"]["random"] = {"amplitude": [0.1] * 4, "cutoff": -1.0}
    with pytest.raises(auv.ScenarioError) as e:
        auv.Scenario.from_dict(d)
    assert e.value.key == "uncertainty.input.random.cutoff"
    d = auv.Scenario.builtin("book-4.3").to_dict()
    d["uncertainty"] = {"force": {"bias": [1.0, 0.0, 0.0, 0.0]}}
    with pytest.raises(auv.ScenarioError, match="backstepping"):
        auv.Scenario.from_dict(d)


def test_monte_carlo_is_deterministic_and_parallel() -> None:
    d = auv.Scenario.builtin("book-6.1-lyapunov-redesign").to_dict()
    d["time"]["end"] = 20.0
    s = auv.Scenario.from_dict(d)
    spread = [0.1, 0.1, 0.1, 0.02, 0.02, 0.02]
    a = auv.monte_carlo(s, runs=8, seed=5, initial_spread=spread, threads=1)
    b = auv.monte_carlo(s, runs=8, seed=5, initial_spread=spread, threads=2)
    assert len(a) == 8
    for attr in ["q0", "final_error", "max_error", "integral_squared_error", "control_effort"]:
        np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr))
    assert a.q0.shape == (8, 6)
    q0 = auv.transforms.from_chained(np.array([-1.0, -0.5, 0.0, -0.5, 0.0, -0.5]))
    assert np.all(np.abs(a.q0 - q0) <= np.array(spread))
    assert not a.failed.any() and a.errors == [None] * 8
    assert np.all(a.max_error >= a.final_error)
    summary = a.summary()
    assert summary["runs"] == 8 and summary["failures"] == 0
    assert summary["median_final_error"] == pytest.approx(np.median(a.final_error), rel=0.2)
    c = auv.monte_carlo(s, runs=8, seed=6, initial_spread=spread)
    assert not np.array_equal(a.q0, c.q0)


def test_monte_carlo_failures_stay_in_their_slot() -> None:
    d = auv.Scenario.builtin("book-4.4").to_dict()
    d["time"]["end"] = 1.0
    d["initial"] = {"chained": [0.0, 8.0, 1.0, 0.0, 0.0, 0.0]}
    r = auv.monte_carlo(d, runs=8, initial_spread=[0, 0, 0, 0.5, 0.5, 0.5], threads=2)
    assert 0 < r.failed.sum() < 8
    for failed, err in zip(r.failed, r.errors):
        assert (err is not None) == failed
        if failed:
            assert isinstance(err, auv.AuvError)


def test_monte_carlo_rejects_bad_studies() -> None:
    s = auv.Scenario.builtin("book-4.3")
    with pytest.raises(ValueError):
        auv.monte_carlo(s, runs=0)
    with pytest.raises(ValueError):
        auv.monte_carlo(s, runs=2, mass_spread=1.5)
    with pytest.raises(ValueError):
        auv.monte_carlo(s, runs=2, initial_spread=[0.1, 0.1])
    with pytest.raises(ValueError):
        auv.monte_carlo(s, runs=2, threads=0)


def test_python_controller_classes_mirror_the_scenarios() -> None:
    c = auv.controllers
    s = auv.Scenario.builtin("book-6.2-robust-backstepping-both")
    d = s.to_dict()
    ctl = d["controller"]
    made = auv.make_scenario(
        controller=c.Backstepping(
            ctl["c1"],
            ctl["c2"],
            ctl["epsilon"],
            ctl["delta"],
            k=ctl["k"],
            mass=d["model"]["mass"],
            matched=c.Redesign(rho=2.0, epsilon=0.1),
            unmatched=c.Redesign(rho=0.5, epsilon=0.1),
        ),
        chained=[-1.0, -0.5, 0.0, -0.5, 0.0, -0.5],
        t_span=(0.0, 300.0),
        step=0.1,
        rtol=1e-7,
        atol=1e-9,
        name=s.name,
        description=s.description,
        uncertainty=d["uncertainty"],
    )
    assert made == s
    dfl = c.DynamicFeedbackLinearization(4.0, 4.0, redesign=c.Redesign(0.79, 0.01))
    assert dfl.to_dict()["redesign"] == {"rho": 0.79, "kappa0": 0.0, "epsilon": 0.01}
    tv = c.TimeVaryingPointStabilization(2.0, 2.0, 0.25, 0.5, redesign=c.Redesign(0.7, 0.1))
    assert tv.to_dict()["redesign"]["rho"] == 0.7


def test_python_controller_classes_validate() -> None:
    c = auv.controllers
    with pytest.raises(ValueError, match="kappa0"):
        c.Redesign(rho=0.5, epsilon=0.1, kappa0=1.0)
    with pytest.raises(ValueError, match="epsilon"):
        c.Redesign(rho=0.5, epsilon=0.0)
    with pytest.raises(ValueError, match="mass"):
        c.Backstepping(2.0, 2.0, 0.25, 0.5, k=2.0, mass=-np.eye(4))
    with pytest.raises(ValueError, match="k"):
        c.Backstepping(2.0, 2.0, 0.25, 0.5, k=-1.0)
    with pytest.raises(TypeError):
        c.DynamicFeedbackLinearization(4.0, 4.0, redesign={"rho": 1.0})  # type: ignore[arg-type]
