"""The columns of a kinematic run's Result that follow from its states (``v``, ``x``, ``u``, the
references and the errors): derived when first read, equal to what the run computes."""

from __future__ import annotations

import pickle
import threading
from pathlib import Path

import auv
import numpy as np
import pytest

SINGULAR = Path(__file__).resolve().parent / "scenarios" / "singular-compensator.toml"
DERIVED = ("v", "x", "u", "q_ref", "v_ref", "x_ref", "u_ref", "q_error", "x_error", "u_error")
KINEMATIC = ["book-4.3", "book-4.4", "book-4.5"]


@pytest.mark.parametrize("name", KINEMATIC)
def test_derived_columns_hold_their_definitions(name: str) -> None:
    r = auv.simulate(auv.Scenario.builtin(name))
    n = len(r.t)
    for key, width in zip(DERIVED, (4, 6, 4, 6, 4, 6, 4, 6, 6, 4), strict=True):
        assert getattr(r, key).shape == (n, width), key
    # The errors are the differences, exactly as the samples take them.
    np.testing.assert_array_equal(r.x_error, r.x - r.x_ref)
    np.testing.assert_array_equal(r.u_error, r.u - r.u_ref)
    # The chained state is T(q), the body inputs F(q)⁻¹u (eqs. 3.23, 3.25).
    np.testing.assert_allclose(r.x, auv.transforms.to_chained(r.q), rtol=0, atol=1e-13)
    np.testing.assert_allclose(r.v, auv.transforms.body_inputs(r.q, r.u), rtol=0, atol=1e-12)
    # Read twice, the same arrays.
    assert r.x is r.x and r.q_ref is r.q_ref


def test_columns_are_derived_from_the_runs_states_not_the_arrays_handed_out() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-4.3"))
    q = r.q.copy()
    r.q[:] = 0.0  # the user's array; the Result derives from the states it integrated
    np.testing.assert_allclose(r.x, auv.transforms.to_chained(q), rtol=0, atol=1e-13)


def test_a_pickled_result_keeps_every_column() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-4.4"), t_eval=np.linspace(0.0, 2.0, 21))
    back = pickle.loads(pickle.dumps(r))
    for key in ("t", "q", "zeta", *DERIVED):
        np.testing.assert_array_equal(getattr(back, key), getattr(r, key), err_msg=key)
    assert back.tracking == r.tracking


def test_simulate_many_derives_the_same_columns_as_simulate() -> None:
    scenarios = [auv.Scenario.builtin(n) for n in KINEMATIC]
    many = auv.simulate_many(scenarios, threads=2)
    for s, m in zip(scenarios, many, strict=True):
        one = auv.simulate(s)
        for key in ("t", "q", "zeta", *DERIVED):
            np.testing.assert_array_equal(getattr(m, key), getattr(one, key), err_msg=key)


def test_a_failed_run_derives_the_columns_of_its_samples() -> None:
    with pytest.raises(auv.SingularityError) as info:
        auv.simulate(auv.Scenario.from_toml(SINGULAR))
    r = info.value.result
    assert not r.success and len(r.t) > 0
    assert r.x.shape == (len(r.t), 6) and np.isfinite(r.x).all()
    np.testing.assert_array_equal(r.x_error, r.x - r.x_ref)


def test_threads_reading_at_once_get_one_set_of_columns() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-4.3"))
    seen: list[int] = []
    barrier = threading.Barrier(4)

    def read() -> None:
        barrier.wait()
        seen.append(id(r.x_error))

    threads = [threading.Thread(target=read) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(set(seen)) == 1


def test_a_point_stabilizer_has_the_origin_as_reference() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-4.5"))
    assert not r.tracking
    np.testing.assert_array_equal(r.q_ref, np.zeros_like(r.q))
    np.testing.assert_array_equal(r.x_error, r.x)
