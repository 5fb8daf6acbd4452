"""Scenarios and closed-loop runs: auv.Scenario, auv.simulate, auv.simulate_many."""

from __future__ import annotations

import pickle
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import auv
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
SINGULAR = ROOT / "tests" / "scenarios" / "singular-compensator.toml"
BOOK_FILES = sorted((ROOT / "examples" / "scenarios").glob("*.toml"))


@pytest.fixture(scope="module")
def book43() -> auv.Scenario:
    return auv.Scenario.builtin("book-4.3")


# ---------------------------------------------------------------------------------------------
# scenarios


def test_builtins_are_listed_and_load() -> None:
    names = auv.scenarios()
    assert "book-4.3-approximate-linearization" in names
    assert sorted(names) == sorted(p.stem for p in BOOK_FILES)
    for name in names:
        assert auv.Scenario.builtin(name).name == name


@pytest.mark.parametrize("path", BOOK_FILES, ids=lambda p: p.stem)
def test_book_scenario_files_load_and_equal_the_builtins(path: Path) -> None:
    s = auv.Scenario.from_toml(path)
    assert s == auv.Scenario.builtin(s.name)
    assert auv.Scenario.from_toml(str(path)) == s


def test_dict_and_toml_round_trip(book43: auv.Scenario) -> None:
    d = book43.to_dict()
    assert d["controller"]["kind"] == "approximate-linearization"
    assert auv.Scenario.from_dict(d) == book43
    assert auv.Scenario.from_toml_str(book43.to_toml()) == book43
    assert auv.Scenario.from_toml_str(auv.Scenario.from_dict(d).to_toml()) == book43
    # numpy values and tuples are accepted
    d["initial"]["chained"] = np.array(d["initial"]["chained"])
    d["reference"]["origin"] = tuple(d["reference"]["origin"])
    assert auv.Scenario.from_dict(d) == book43


def test_scenarios_pickle_through_toml(book43: auv.Scenario) -> None:
    assert pickle.loads(pickle.dumps(book43)) == book43


def test_bad_dict_raises_scenario_error_with_key(book43: auv.Scenario) -> None:
    d = book43.to_dict()
    d["controller"]["poles"] = [1.0] * 6
    with pytest.raises(auv.ScenarioError) as info:
        auv.Scenario.from_dict(d)
    assert info.value.key == "controller.poles"
    d = book43.to_dict()
    d["controller"]["polls"] = [1.0] * 6
    with pytest.raises(auv.ScenarioError) as info:
        auv.Scenario.from_dict(d)
    assert "polls" in str(info.value)
    with pytest.raises(TypeError):
        auv.Scenario.from_dict({"name": object()})


def test_missing_file_and_unknown_builtin() -> None:
    with pytest.raises(auv.ScenarioError) as info:
        auv.Scenario.from_toml("/nonexistent/x.toml")
    assert info.value.path == "/nonexistent/x.toml"
    with pytest.raises(auv.ScenarioError, match="book-4.3"):
        auv.Scenario.builtin("nope")


# ---------------------------------------------------------------------------------------------
# simulate


# The line-of-sight built-ins have no chained form: tests/test_guidance.py runs them.
CHAINED = [
    n
    for n in auv.scenarios()
    if auv.Scenario.builtin(n).to_dict()["controller"]["kind"] != "line-of-sight"
]


@pytest.mark.parametrize("name", CHAINED)
def test_book_scenarios_run(name: str) -> None:
    r = auv.simulate(auv.Scenario.builtin(name))
    n = r.t.size
    assert n > 100 and r.success and r.status == 0
    for attr, cols in [("q", 6), ("v", 4), ("x", 6), ("u", 4), ("q_ref", 6), ("x_ref", 6)]:
        assert getattr(r, attr).shape == (n, cols), attr
    assert set(r.stats) == {"nfev", "naccept", "nreject"}
    assert r.stats["nfev"] > 0
    np.testing.assert_allclose(r.x_error, r.x - r.x_ref)
    if not r.tracking:
        # point stabilization in power form: slow (|p| shrinks); the printed eq. 4.40 diverges;
        # the robust designs of chapter 6 end near (not at) the origin under their disturbance.
        # §4.5.4 starts 36.65 from the origin and ends at 7.4 (the printed law at 36.4).
        p = auv.transforms.to_power(r.x)
        first, last = np.linalg.norm(p[0]), np.linalg.norm(p[-1])
        q_first, q_last = np.linalg.norm(r.q[0]), np.linalg.norm(r.q[-1])
        if name.endswith("as-printed"):
            assert last > 0.5 * first and q_last > 0.9 * q_first
        elif name.startswith("book-4.5"):
            assert abs(q_first - 36.65) < 0.01 and q_last < 0.25 * q_first, (q_first, q_last)
        else:
            assert last < 0.2 * first, name
    elif name.startswith("book-6"):
        # tracking under input uncertainty: within the redesign's ultimate bound
        assert np.abs(r.x_error[-1]).max() < 0.1, name
    elif name.startswith("remus100-actuated"):
        # on propeller and fins: sub-metre in still water and in the current (the bound from
        # the gains is tested in crates/auv-core/tests/actuated_remus100.rs)
        assert r.fins is not None and r.fins.shape == (n, 4)
        e = np.linalg.norm(r.q_error[-1, :3])
        assert e < 1.0, (name, e)
    elif name.startswith("remus100"):
        # the chapter-4 laws on the 6-DOF REMUS 100: sway and heave leave a 0.1-0.2 m residual
        # (docs/robustness.md), not the kinematic 1e-7 m
        assert r.nu is not None and r.nu.shape == (n, 6)
        e = np.linalg.norm(r.q_error[-1, :3])
        assert 0.05 < e < 0.3, (name, e)
    else:
        assert np.abs(r.x_error[-1]).max() < 1e-2, name


def test_compensator_and_angle_wrapping() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-4.4"))
    assert r.zeta.shape == (r.t.size, 2)
    assert auv.simulate(auv.Scenario.builtin("book-4.3")).zeta.shape[1] == 0
    d = r.q - r.q_ref
    np.testing.assert_allclose(r.q_error[:, :3], d[:, :3])
    assert np.all(np.abs(r.q_error[:, 3:]) <= np.pi)


def test_point_stabilizer_reference_is_the_origin() -> None:
    r = auv.simulate(auv.Scenario.builtin("book-4.5-point-stabilization"))
    assert not r.tracking
    assert not r.q_ref.any() and not r.x_ref.any()
    np.testing.assert_allclose(r.x_error, r.x)
    np.testing.assert_array_equal(r.u_error, r.u)
    # The errors are taken against the origin, the angle errors wrapped to (-pi, pi].
    np.testing.assert_array_equal(r.q_error[:, :3], r.q[:, :3])
    wrapped = np.angle(np.exp(1j * r.q[:, 3:]))
    np.testing.assert_allclose(r.q_error[:, 3:], wrapped, atol=1e-15)


def test_overrides(book43: auv.Scenario) -> None:
    plain = auv.simulate(book43)
    tight = auv.simulate(book43, rtol=1e-10, atol=1e-12)
    assert tight.stats["nfev"] > plain.stats["nfev"]
    grid = np.linspace(0.0, 10.0, 11)
    r = auv.simulate(book43, t_eval=grid[::2])
    np.testing.assert_array_equal(r.t, grid[::2])
    with pytest.raises(ValueError, match="rtol"):
        auv.simulate(book43, rtol=-1.0)
    with pytest.raises(ValueError, match="t_eval"):
        auv.simulate(book43, t_eval=[0.0, 20.0])


class _Float(float):
    """A float subclass: not read by the list fast path, but by numpy."""


@pytest.mark.parametrize(
    "t_eval",
    [
        [0.0, 2.5, 10.0],  # a list of floats: read without numpy
        (0.0, 2.5, 10.0),  # a tuple of floats: the same
        [0, 2.5, 10],  # ints among them: numpy
        [_Float(0.0), 2.5, 10.0],  # a float subclass: numpy
        np.array([0.0, 2.5, 10.0], dtype=np.float32),
    ],
)
def test_t_eval_reads_the_same_from_any_sequence(book43: auv.Scenario, t_eval: Any) -> None:
    expected = auv.simulate(book43, t_eval=np.array([0.0, 2.5, 10.0]))
    r = auv.simulate(book43, t_eval=t_eval)
    np.testing.assert_array_equal(r.t, expected.t)
    np.testing.assert_array_equal(r.q, expected.q)


@pytest.mark.parametrize(
    ("t_eval", "error", "match"),
    [
        ([0.0, float("nan")], ValueError, "t_eval"),
        ([[0.0, 1.0]], ValueError, "one-dimensional"),
        ([0.0, "1.0"], TypeError, "t_eval"),
        ((0.0, 1j), TypeError, "t_eval"),
    ],
)
def test_t_eval_errors_are_the_same_from_lists(
    book43: auv.Scenario, t_eval: Any, error: type, match: str
) -> None:
    with pytest.raises(error, match=match):
        auv.simulate(book43, t_eval=t_eval)


def test_simulate_accepts_paths_and_dicts(book43: auv.Scenario) -> None:
    a = auv.simulate(book43)
    b = auv.simulate(book43.to_dict())
    c = auv.simulate(ROOT / "examples" / "scenarios" / "book-4.3-approximate-linearization.toml")
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.q, c.q)
    with pytest.raises(TypeError):
        auv.simulate(3)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="unexpected"):
        auv.simulate(book43, controler=None)


def test_singularity_raises_with_the_partial_result() -> None:
    with pytest.raises(auv.SingularityError) as info:
        auv.simulate(auv.Scenario.from_toml(SINGULAR))
    e = info.value
    assert e.kind == "zeta1_zero"
    assert e.time is not None and 0.0 < e.time < 10.0
    r = e.result
    assert isinstance(r, auv.Result) and not r.success and r.status == -1
    assert r.t.size > 0 and r.t[-1] <= e.time
    partial = auv.simulate(auv.Scenario.from_toml(SINGULAR), ignore_errors=True)
    assert not partial.success
    np.testing.assert_array_equal(partial.q, r.q)


def test_result_pickles(book43: auv.Scenario) -> None:
    r = auv.simulate(book43, t_eval=[0.0, 1.0])
    r2 = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(r2.q, r.q)
    assert r2.stats == r.stats and r2.message == r.message


def test_an_unpickled_result_records_the_same_file(book43: auv.Scenario, tmp_path) -> None:
    r = auv.simulate(book43, rtol=1e-5, t_eval=np.linspace(0.0, 2.0, 41))
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    assert r.to_mcap(a)["samples"] == 41
    assert pickle.loads(pickle.dumps(r)).to_mcap(b)["samples"] == 41
    assert a.read_bytes() == b.read_bytes()


def test_a_result_with_a_python_reference_records_but_does_not_pickle_the_callable(
    book43: auv.Scenario, tmp_path
) -> None:
    r = auv.simulate(book43, reference=sinusoid_flat, t_eval=[0.0, 0.5, 1.0])
    assert r.to_mcap(tmp_path / "a.mcap")["samples"] == 3
    with pytest.raises(ValueError, match="Python reference callable"):
        pickle.loads(pickle.dumps(r)).to_mcap(tmp_path / "b.mcap")


# ---------------------------------------------------------------------------------------------
# Python objects instead of files


def sinusoid_flat(t: float) -> tuple[list[float], list[float], list[float]]:
    a, w = 1.0, np.pi
    return (
        [t, a * np.sin(w * t), 1.0, 0.0],
        [1.0, a * w * np.cos(w * t), 0.0, 0.0],
        [0.0, -a * w * w * np.sin(w * t), 0.0, 0.0],
    )


def test_python_reference_reproduces_the_builtin_sinusoid(book43: auv.Scenario) -> None:
    builtin = auv.simulate(book43)
    ours = auv.simulate(book43, reference=auv.reference.FlatReference(sinusoid_flat))
    np.testing.assert_allclose(ours.q_ref, builtin.q_ref, atol=1e-9)
    np.testing.assert_allclose(ours.q, builtin.q, atol=1e-6)
    plain = auv.simulate(book43, reference=sinusoid_flat)
    np.testing.assert_array_equal(plain.q, ours.q)


class Boom(Exception):
    pass


def test_python_reference_exception_propagates(book43: auv.Scenario) -> None:
    def bad(t: float) -> Any:
        if t > 1.0:
            raise Boom("t > 1")
        return sinusoid_flat(t)

    with pytest.raises(Boom, match="t > 1") as info:
        auv.simulate(book43, reference=bad)
    # Unchanged but for the samples computed before it.
    r = info.value.result
    assert not r.success and 90 <= len(r.t) and r.t[-1] <= 1.0
    np.testing.assert_array_equal(r.t, auv.simulate(book43).t[: len(r.t)])
    with pytest.raises(ValueError, match="reference"):
        auv.simulate(book43, reference=lambda t: ([0.0] * 3, [1.0] * 4, [0.0] * 4))
    with pytest.raises(TypeError):
        auv.simulate(book43, reference=lambda t: 3.0)
    with pytest.raises(TypeError):
        auv.reference.FlatReference(3)  # type: ignore[arg-type]


def test_a_python_reference_is_called_only_where_the_run_needs_it(book43: auv.Scenario) -> None:
    # The built-in references are evaluated 16 output times ahead of the samples; a Python
    # callable is not: past the time where it raises, it is called once, by the step that
    # raised, and not at the output times beyond (up to 6.3 s from the sample at 4.8 s).
    calls: list[float] = []

    def bad(t: float) -> Any:
        calls.append(t)
        if t > 5.0:
            raise Boom("t > 5")
        return sinusoid_flat(t)

    with pytest.raises(Boom) as info:
        auv.simulate(book43, reference=bad, t_eval=np.linspace(0.0, 10.0, 101))
    assert info.value.result.t[-1] >= 4.8
    assert sum(t > 5.0 for t in calls) == 1
    assert calls[-1] > 5.0


def test_a_python_reference_that_turns_nan_fails_at_that_time_and_keeps_the_result(
    book43: auv.Scenario,
) -> None:
    def nan_after_2(t: float) -> Any:
        value, rate, accel = sinusoid_flat(t)
        if t > 2.0:
            value[1] = float("nan")
        return value, rate, accel

    with pytest.raises(auv.IntegrationError, match=r"at t = 2\.") as info:
        auv.simulate(book43, reference=nan_after_2)
    e = info.value
    assert 2.0 < e.time < 2.2
    assert isinstance(e.__cause__, ValueError) and "flat outputs" in str(e.__cause__)
    # Every sample of the grid up to the last accepted step, before t = 2.
    r = e.result
    assert not r.success and len(r.t) >= 190 and r.t[-1] <= 2.0
    np.testing.assert_array_equal(r.t, auv.simulate(book43).t[: len(r.t)])
    assert np.isfinite(r.q).all() and np.isfinite(r.q_ref).all()
    partial = auv.simulate(book43, reference=nan_after_2, ignore_errors=True)
    assert not partial.success
    np.testing.assert_array_equal(partial.q, r.q)


def test_a_python_reference_that_fails_only_at_an_output_time_fails_that_sample(
    book43: auv.Scenario,
) -> None:
    # NaN at t = 5 exactly, where no stage of the integrator evaluates the reference: the
    # sample there fails (not the right-hand side), with its time and the samples before it.
    def nan_at_5(t: float) -> Any:
        value, rate, accel = sinusoid_flat(t)
        if t == 5.0:
            value[1] = float("nan")
        return value, rate, accel

    with pytest.raises(auv.IntegrationError, match=r"^the sample at t = 5 failed: ") as info:
        auv.simulate(book43, reference=nan_at_5)
    e = info.value
    assert e.time == 5.0
    assert isinstance(e.__cause__, ValueError) and "flat outputs" in str(e.__cause__)
    np.testing.assert_array_equal(e.result.t, auv.simulate(book43).t[:500])


def test_simulate_from_objects_equals_the_file(book43: auv.Scenario) -> None:
    r = auv.simulate(
        controller=auv.controllers.ApproximateLinearization(poles=[-2.0] * 6),
        reference=auv.reference.Sinusoid(1.0, np.pi, origin=[0.0, 0.0, 1.0]),
        chained=[1.0, np.pi, 2.0, 0.0, 3.0, 0.0],
        t_span=(0.0, 10.0),
    )
    np.testing.assert_array_equal(r.q, auv.simulate(book43).q)
    s = auv.make_scenario(
        controller=auv.controllers.DynamicFeedbackLinearization(kv=4.0, kp=[4.0] * 4),
        reference=auv.reference.Helix(radius=1.0, omega=0.5, speed=1.0),
        q0=[0.5, 1.5, 0.2, 0.0, 0.0, 0.3],
        t_span=(0.0, 8.0),
    )
    assert auv.simulate(s).success
    line = auv.simulate(
        controller=auv.controllers.ApproximateLinearization(poles=[-1.0] * 6),
        reference=auv.reference.StraightLine([0.0, 0.0, 1.0], [1.0, 0.5, 0.0]),
        q0=[0.5, -0.5, 1.5, 0.0, 0.0, 0.2],
        t_span=(0.0, 10.0),
    )
    assert np.abs(line.q_error[-1]).max() < 1e-2
    callable_ref = auv.simulate(
        controller=auv.controllers.ApproximateLinearization(poles=[-2.0] * 6),
        reference=sinusoid_flat,
        chained=[1.0, np.pi, 2.0, 0.0, 3.0, 0.0],
        t_span=(0.0, 10.0),
    )
    np.testing.assert_allclose(callable_ref.q, r.q, atol=1e-6)
    stab = auv.simulate(
        controller=auv.controllers.TimeVaryingPointStabilization(2.0, 2.0, 0.25, 0.5),
        power=[-5.0, -2.0, -7.0, -5.0, 0.5, 0.1],
        t_span=(0.0, 120.0),
        step=0.05,
    )
    np.testing.assert_array_equal(
        stab.q, auv.simulate(auv.Scenario.builtin("book-4.5-point-stabilization")).q
    )


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: auv.reference.Sinusoid(1.0, float("nan")), "omega"),
        (lambda: auv.reference.Sinusoid(1.0, 1.0, speed=0.0), "speed"),
        (lambda: auv.reference.Sinusoid(1.0, 1.0, origin=[0.0, 0.0]), "origin"),
        (lambda: auv.reference.Helix(-1.0, 1.0, 1.0), "radius"),
        (lambda: auv.reference.StraightLine([0, 0, np.inf], [1, 0, 0]), "start"),
        (lambda: auv.reference.Waypoints([[0, 0, 0], [0, 0, 0]], 1.0, 5.0), "waypoints"),
        (lambda: auv.reference.Waypoints([[0, 0, 0], [50, 0, 0]], 1.0, -5.0), "turn_radius"),
        (lambda: auv.reference.Waypoints([[0, 0, 0], [50, 0, 0]], 0.0, 5.0), "speed"),
        (lambda: auv.controllers.ApproximateLinearization(poles=[1.0] * 6), "poles"),
        (lambda: auv.controllers.ApproximateLinearization(), "poles"),
        (lambda: auv.controllers.ApproximateLinearization(gains=[1.0] * 5), "gains"),
        (lambda: auv.controllers.DynamicFeedbackLinearization(kv=-1.0, kp=1.0), "kv"),
        (lambda: auv.controllers.DynamicFeedbackLinearization(kv=1.0, kp=[1.0, 2.0]), "kp"),
        (lambda: auv.controllers.TimeVaryingPointStabilization(-2, 2, 0.25, 0.5), "c1"),
        (
            lambda: auv.controllers.TimeVaryingPointStabilization(2, 2, 0.25, 0.5, form="x"),
            "form",
        ),
    ],
)
def test_constructors_validate_and_name_the_parameter(make: Any, name: str) -> None:
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        make()


def test_make_scenario_needs_one_initial_state() -> None:
    ctl = auv.controllers.ApproximateLinearization(poles=[-2.0] * 6)
    with pytest.raises(ValueError, match="q0"):
        auv.make_scenario(controller=ctl, reference=auv.reference.Sinusoid(1.0, 1.0))


# ---------------------------------------------------------------------------------------------
# simulate_many


def sweep(n: int = 6) -> list[dict[str, Any]]:
    base = auv.Scenario.builtin("book-4.3").to_dict()
    out = []
    for i in range(n):
        d = dict(base, name=f"p{i}")
        d["controller"] = {"kind": "approximate-linearization", "poles": [-1.0 - 0.5 * i] * 6}
        out.append(d)
    return out


def test_simulate_many_is_ordered_and_deterministic() -> None:
    items = sweep()
    one = [auv.simulate(s) for s in items]
    for threads in (1, 3, None):
        many = auv.simulate_many(items, threads=threads)
        assert [r.name for r in many] == [f"p{i}" for i in range(6)]
        for a, b in zip(one, many):
            np.testing.assert_array_equal(a.q, b.q)


def test_simulate_many_accepts_a_generator_and_puts_errors_in_their_slot() -> None:
    bad_dict = dict(sweep(1)[0], controller={"kind": "nope"})

    def gen() -> Any:
        yield auv.Scenario.builtin("book-4.3")
        yield auv.Scenario.from_toml(SINGULAR)
        yield bad_dict
        yield auv.Scenario.builtin("book-4.4")

    out = auv.simulate_many(gen(), threads=2)
    assert isinstance(out[0], auv.Result) and out[0].success
    assert isinstance(out[1], auv.SingularityError) and not out[1].result.success
    assert isinstance(out[2], auv.ScenarioError)
    assert isinstance(out[3], auv.Result) and out[3].success
    assert auv.simulate_many([]) == []
    with pytest.raises(ValueError, match="threads"):
        auv.simulate_many(sweep(1), threads=0)


def test_simulate_releases_the_gil() -> None:
    # While a long run is in Rust, a Python thread keeps running.
    s = auv.Scenario.builtin("book-4.5-point-stabilization")
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        before = ticks
        auv.simulate_many([s] * 4, threads=1)
        during = ticks - before
    finally:
        done.set()
        t.join()
    assert during > 1000


def test_simulate_many_with_a_thread_pool_executor() -> None:
    items = sweep(4) + [auv.Scenario.from_toml(SINGULAR)]
    with ThreadPoolExecutor(max_workers=3) as ex:
        out = auv.simulate_many(items, executor=ex)
    direct = auv.simulate_many(items)
    for a, b in zip(out[:4], direct[:4]):
        np.testing.assert_array_equal(a.q, b.q)
    assert isinstance(out[4], auv.SingularityError)


def test_simulate_many_on_a_dask_local_cluster(tmp_path: Path) -> None:
    distributed = pytest.importorskip("dask.distributed")
    import dask

    items = sweep(3) + [auv.Scenario.from_toml(SINGULAR)]
    with (
        # The workers' scratch space, which would otherwise stay in /tmp/dask-scratch-space.
        dask.config.set({"temporary-directory": str(tmp_path)}),
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        out = auv.simulate_many(items, executor=client)
    direct = auv.simulate_many(items)
    for a, b in zip(out[:3], direct[:3]):
        assert isinstance(a, auv.Result)
        np.testing.assert_array_equal(a.q, b.q)
    assert isinstance(out[3], auv.SingularityError)
    assert out[3].kind == "zeta1_zero" and not out[3].result.success


# ---------------------------------------------------------------------------------------------
# no input panics, crashes or hangs

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

ALLOWED = (auv.AuvError, ValueError, TypeError)
any_float = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=40, deadline=None)
@given(
    rtol=st.one_of(st.none(), any_float),
    atol=st.one_of(st.none(), any_float),
    t_eval=st.one_of(st.none(), st.lists(any_float, max_size=4)),
)
def test_simulate_overrides_never_panic(rtol: Any, atol: Any, t_eval: Any) -> None:
    s = auv.Scenario.builtin("book-4.3")
    try:
        r = auv.simulate(s, rtol=rtol, atol=atol, t_eval=t_eval)
    except ALLOWED:
        return
    assert np.isfinite(r.q).all()


@settings(max_examples=60, deadline=None)
@given(
    value=st.one_of(
        any_float,
        st.integers(min_value=-(2**70), max_value=2**70),
        st.text(max_size=4),
        st.lists(any_float, max_size=7),
        st.none(),
        st.booleans(),
    ),
    table=st.sampled_from(["controller", "reference", "initial", "time", "solver"]),
    key=st.sampled_from(["poles", "amplitude", "chained", "end", "rtol", "kind", "q", "x"]),
)
def test_any_scenario_dict_value_is_validated(value: Any, table: str, key: str) -> None:
    d = auv.Scenario.builtin("book-4.3").to_dict()
    d[table][key] = value
    try:
        s = auv.Scenario.from_dict(d)
    except ALLOWED:
        return
    try:
        auv.simulate(s, t_eval=[0.0, 0.5])
    except ALLOWED:
        pass


def test_integer_too_large_for_toml_is_a_value_error() -> None:
    d = auv.Scenario.builtin("book-4.3").to_dict()
    d["controller"]["poles"] = 2**63
    with pytest.raises(ValueError, match="controller.poles"):
        auv.Scenario.from_dict(d)


def test_simulate_is_the_same_after_a_pause_back_to_back_and_in_a_batch(
    book43: auv.Scenario,
) -> None:
    """A call after a pause, calls back to back and a run of simulate_many give the same
    bits."""
    fine = np.linspace(0.0, 10.0, 5001)
    coarse = np.linspace(0.0, 10.0, 201)
    arrays = ("t", "q", "v", "x", "u", "q_ref", "v_ref", "x_ref", "u_ref", "q_error")
    for t_eval in (None, fine, coarse):
        time.sleep(0.01)
        first = auv.simulate(book43, t_eval=t_eval)
        runs = [auv.simulate(book43, t_eval=t_eval) for _ in range(3)]  # back to back
        (single,) = auv.simulate_many([book43], threads=1, t_eval=t_eval)
        for r in [*runs, single]:
            for name in arrays:
                np.testing.assert_array_equal(getattr(r, name), getattr(first, name))
            assert r.stats == first.stats


def test_a_waypoint_path_is_flown_from_python() -> None:
    path = auv.reference.Waypoints(
        [[0, 0, 5], [120, 0, 5], [200, 60, 10], [320, 60, 10]],
        speed=1.2,
        turn_radius=20.0,
        max_turn_rate_deg=3.0,
        max_acceleration=0.05,
        max_dive_angle_deg=15.0,
    )
    builtin = auv.Scenario.builtin("remus100-actuated-4.4-waypoints")
    d = builtin.to_dict()
    assert d["reference"] == path.to_dict()
    r = auv.simulate(d)
    np.testing.assert_array_equal(r.q, auv.simulate(builtin).q)
    assert np.linalg.norm(r.q_error[-1, :3]) < 0.01
