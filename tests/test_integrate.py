"""auv.integrate against scipy's solve_ivp(method="RK45"): same steps, same solution."""

from __future__ import annotations

from typing import Any, Callable

import auv
import numpy as np
import pytest

scipy_integrate = pytest.importorskip("scipy.integrate")

MU = 0.012277471
ARENSTORF_Y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]
ARENSTORF_T = 17.0652165601579625588917206249


def arenstorf(_t: float, y: np.ndarray) -> np.ndarray:
    x, vx, yy, vy = y
    mu2 = 1.0 - MU
    d1 = ((x + MU) ** 2 + yy**2) ** 1.5
    d2 = ((x - mu2) ** 2 + yy**2) ** 1.5
    ax = x + 2.0 * vy - mu2 * (x + MU) / d1 - MU * (x - mu2) / d2
    ay = yy - 2.0 * vx - mu2 * yy / d1 - MU * yy / d2
    return np.array([vx, ax, vy, ay])


def decay(_t: float, y: np.ndarray) -> np.ndarray:
    return -0.5 * y


def oscillator(_t: float, y: np.ndarray) -> np.ndarray:
    return np.array([y[1], -y[0]])


def both(
    fun: Callable[[float, np.ndarray], np.ndarray], t_span: Any, y0: Any, **kw: Any
) -> tuple[Any, Any]:
    ours = auv.integrate(fun, t_span, y0, **kw)
    theirs = scipy_integrate.solve_ivp(fun, t_span, y0, method="RK45", **kw)
    return ours, theirs


def same_steps(ours: Any, theirs: Any, *, dense_t: bool = True) -> None:
    """Same status and work; with ``dense_t`` (no t_eval) scipy's t are its steps."""
    assert ours.status == theirs.status
    assert ours.success == theirs.success
    assert ours.nfev == theirs.nfev
    if dense_t:
        assert ours.naccept == len(theirs.t) - 1


CASES = {
    "arenstorf": (arenstorf, (0.0, ARENSTORF_T), ARENSTORF_Y0, {"rtol": 1e-6, "atol": 1e-9}),
    "arenstorf_tight": (
        arenstorf,
        (0.0, ARENSTORF_T),
        ARENSTORF_Y0,
        {"rtol": 1e-10, "atol": 1e-12},
    ),
    "decay": (decay, (0.0, 10.0), [2.0, 4.0, 8.0], {}),
    "decay_backward": (decay, (10.0, 0.0), [1.0], {"rtol": 1e-6}),
    "oscillator": (oscillator, (0.0, 20.0), [1.0, 0.0], {"rtol": 1e-8, "atol": 1e-10}),
    "oscillator_max_step": (oscillator, (0.0, 10.0), [1.0, 0.0], {"max_step": 0.1}),
    "oscillator_first_step": (oscillator, (0.0, 5.0), [0.0, 1.0], {"first_step": 1e-3}),
    "per_component_atol": (
        arenstorf,
        (0.0, ARENSTORF_T),
        ARENSTORF_Y0,
        {"rtol": 1e-7, "atol": [1e-9, 1e-8, 1e-9, 1e-8]},
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_steps_and_solution_match_scipy(name: str) -> None:
    fun, span, y0, kw = CASES[name]
    ours, theirs = both(fun, span, y0, **kw)
    same_steps(ours, theirs)
    # scipy's sol.t are the accepted steps: the same times, up to rounding (scipy sums the
    # stages with numpy's dot, in another order, and numpy picks its kernel by CPU), which the
    # Arenstorf orbit amplifies (to a few 1e-9 at rtol 1e-6 on some CPUs).
    assert ours.t.shape == theirs.t.shape
    assert ours.y.shape == theirs.y.shape == (len(y0), theirs.t.size)
    tol = 1e-7 if name.startswith("arenstorf") else 1e-9
    np.testing.assert_allclose(ours.t, theirs.t, rtol=0, atol=tol)
    np.testing.assert_allclose(ours.y, theirs.y, rtol=0, atol=tol)
    assert ours.naccept + ours.nreject > 0
    start = 1 if "first_step" in kw else 2  # f(t0, y0), and one more to choose the step
    assert ours.nfev == start + 6 * (ours.naccept + ours.nreject)


def test_nreject_matches_scipy_via_nfev() -> None:
    # scipy does not report rejections; with nfev = 2 + 6 (naccept + nreject) and the same
    # naccept, nfev equality pins nreject too.
    ours, theirs = both(arenstorf, (0.0, ARENSTORF_T), ARENSTORF_Y0, rtol=1e-6, atol=1e-9)
    assert ours.naccept == len(theirs.t) - 1
    assert ours.nreject == (theirs.nfev - 2) // 6 - (len(theirs.t) - 1)
    assert ours.nreject > 0


def test_t_eval_matches_scipy() -> None:
    t_eval = np.linspace(0.0, ARENSTORF_T, 57)
    ours, theirs = both(
        arenstorf, (0.0, ARENSTORF_T), ARENSTORF_Y0, rtol=1e-8, atol=1e-10, t_eval=t_eval
    )
    same_steps(ours, theirs, dense_t=False)
    np.testing.assert_array_equal(ours.t, theirs.t)
    np.testing.assert_allclose(ours.y, theirs.y, rtol=1e-6, atol=1e-6)


def test_strided_t_eval_and_y0_are_accepted() -> None:
    t_eval = np.linspace(0.0, 10.0, 41)[::4]
    y0 = np.array([[1.0, 9.0], [0.0, 9.0]])[:, 0]
    ours, theirs = both(oscillator, (0.0, 10.0), y0, t_eval=t_eval)
    same_steps(ours, theirs, dense_t=False)
    np.testing.assert_allclose(ours.y, theirs.y, rtol=1e-10, atol=1e-10)


def test_events_match_scipy() -> None:
    def cross(_t: float, y: np.ndarray) -> float:
        return float(y[0])

    def rising(_t: float, y: np.ndarray) -> float:
        return float(y[1])

    rising.direction = 1.0  # type: ignore[attr-defined]
    ours, theirs = both(oscillator, (0.0, 20.0), [1.0, 0.0], rtol=1e-8, events=[cross, rising])
    same_steps(ours, theirs)
    for a, b in zip(ours.t_events, theirs.t_events):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10)
    for a, b in zip(ours.y_events, theirs.y_events):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, atol=1e-8)
    np.testing.assert_allclose(ours.t_events[0], np.pi / 2 + np.pi * np.arange(6), atol=1e-6)


def test_terminal_event_matches_scipy() -> None:
    def hit(_t: float, y: np.ndarray) -> float:
        return float(y[0] - 0.5)

    hit.terminal = True  # type: ignore[attr-defined]
    hit.direction = -1  # type: ignore[attr-defined]
    ours, theirs = both(oscillator, (0.0, 20.0), [1.0, 0.0], events=hit)
    same_steps(ours, theirs)
    assert ours.status == 1 and ours.message == theirs.message
    np.testing.assert_allclose(ours.t[-1], theirs.t[-1], rtol=1e-12)
    np.testing.assert_allclose(ours.t_events[0], np.arccos(0.5), atol=1e-4)


def test_dense_output_matches_scipy() -> None:
    ours, theirs = both(arenstorf, (0.0, 3.0), ARENSTORF_Y0, rtol=1e-8, dense_output=True)
    ts = np.linspace(0.0, 3.0, 101)
    assert ours.sol is not None
    np.testing.assert_allclose(ours.sol(ts), theirs.sol(ts), rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(ours.sol(1.5), theirs.sol(1.5), rtol=1e-7, atol=1e-7)
    assert ours.sol.t_min == 0.0 and ours.sol.t_max == 3.0
    np.testing.assert_allclose(ours.sol.ts, theirs.sol.ts, rtol=0, atol=1e-9)
    assert ours.sol.n_segments == theirs.sol.n_segments
    assert ours.sol.ascending == theirs.sol.ascending
    # Outside the span both extrapolate the last interpolant.
    np.testing.assert_allclose(ours.sol(3.1), theirs.sol(3.1), rtol=1e-7, atol=1e-7)
    with pytest.raises(ValueError, match="1-D"):
        ours.sol(np.zeros((2, 2)))
    assert auv.integrate(decay, (0.0, 1.0), [1.0]).sol is None


# ---------------------------------------------------------------------------------------------
# errors


class Boom(Exception):
    pass


def test_exception_in_fun_propagates_unchanged() -> None:
    calls = []

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        calls.append(t)
        if len(calls) > 5:
            raise Boom("from fun")
        return -y

    with pytest.raises(Boom, match="from fun"):
        auv.integrate(fun, (0.0, 1.0), [1.0])


def test_exception_in_event_propagates_unchanged() -> None:
    def event(_t: float, _y: np.ndarray) -> float:
        raise KeyError("event")

    with pytest.raises(KeyError):
        auv.integrate(decay, (0.0, 1.0), [1.0], events=event)


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"atol": [1e-6, 1e-6]}, "atol"),
        ({"atol": -1.0}, "atol"),
        ({"t_eval": [0.0, 2.0]}, "t_eval"),
        ({"max_step": 0.0}, "max_step"),
        ({"first_step": 5.0}, "first_step"),
    ],
)
def test_invalid_options_raise_value_error(kw: dict[str, Any], name: str) -> None:
    with pytest.raises(ValueError, match=name):
        auv.integrate(decay, (0.0, 1.0), [1.0], **kw)


def test_bad_arguments() -> None:
    with pytest.raises(TypeError):
        auv.integrate(3, (0.0, 1.0), [1.0])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="t_span"):
        auv.integrate(decay, (0.0, 1.0, 2.0), [1.0])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="y0"):
        auv.integrate(decay, (0.0, 1.0), [[1.0]])
    with pytest.raises(ValueError, match="y0"):
        auv.integrate(decay, (0.0, 1.0), [np.nan])
    with pytest.raises(ValueError, match=r"fun\(t, y\)"):
        auv.integrate(lambda t, y: [1.0, 2.0], (0.0, 1.0), [1.0])
    with pytest.raises(TypeError):
        auv.integrate(lambda t, y: ["a"], (0.0, 1.0), [1.0])


def test_non_finite_derivative_fails_without_raising() -> None:
    r = auv.integrate(lambda t, y: y * np.inf, (0.0, 1.0), [1.0])
    assert r.status == -1 and not r.success
    assert "non-finite" in r.message


def test_empty_state_and_large_state() -> None:
    r = auv.integrate(lambda t, y: y, (0.0, 1.0), np.zeros(0))
    assert r.success and r.y.shape[0] == 0
    n = 50
    a = -np.linspace(0.1, 2.0, n)
    ours, theirs = both(lambda t, y: a * y, (0.0, 3.0), np.ones(n))
    same_steps(ours, theirs)


# ---------------------------------------------------------------------------------------------
# no input panics, crashes or hangs

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

ALLOWED = (auv.AuvError, ValueError, TypeError)
floats_any = st.floats(allow_nan=True, allow_infinity=True)
arrays_any = hnp.arrays(
    dtype=st.sampled_from([np.float64, np.float32, np.int64, np.bool_, np.complex128]),
    shape=hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
    elements=None,
)


@pytest.mark.filterwarnings("ignore:At least one element of `rtol` is too small")
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    y0=arrays_any,
    t0=floats_any,
    # An infinite end runs until a terminal event (test_infinite_end_with_a_terminal_event).
    tf=floats_any.filter(lambda x: not np.isinf(x)),
    rtol=floats_any,
    atol=st.one_of(floats_any, arrays_any),
    first_step=st.one_of(st.none(), floats_any),
    max_step=floats_any,
)
def test_integrate_never_panics(
    y0: Any, t0: float, tf: float, rtol: float, atol: Any, first_step: Any, max_step: float
) -> None:
    try:
        r = auv.integrate(
            lambda t, y: -y,
            (t0, tf),
            y0,
            rtol=rtol,
            atol=atol,
            first_step=first_step,
            max_step=max_step,
        )
    except ALLOWED:
        return
    assert r.status in (-1, 0, 1)
    assert np.isfinite(r.y).all()


@settings(max_examples=40, deadline=None)
@given(out=st.one_of(arrays_any, st.none(), st.text(max_size=3), floats_any))
def test_integrate_survives_any_return_value_of_fun(out: Any) -> None:
    try:
        auv.integrate(lambda t, y: out, (0.0, 1.0), [1.0, 2.0])
    except ALLOWED:
        pass


# ---------------------------------------------------------------------------------------------
# scipy's interface: the cases its own test suite (tests/test_scipy_ivp_suite.py) leaves out


def test_result_is_a_dict_with_attributes_and_pickles() -> None:
    import pickle

    r = auv.integrate(
        oscillator, (0.0, 2.0), [1.0, 0.0], dense_output=True, events=lambda t, y: y[0]
    )
    assert isinstance(r, dict) and r["nfev"] == r.nfev
    assert {"t", "y", "sol", "t_events", "y_events", "nfev", "status", "message"} <= set(r)
    back = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(back.y, r.y)
    np.testing.assert_array_equal(back.t_events[0], r.t_events[0])
    ts = np.linspace(-0.5, 2.5, 31)
    np.testing.assert_array_equal(back.sol(ts), r.sol(ts))
    assert back.sol.n_segments == r.sol.n_segments
    assert "nfev" in repr(r) and "nfev" in dir(r)
    with pytest.raises(AttributeError):
        r.nonexistent  # noqa: B018


def test_args_vectorized_and_method_match_scipy() -> None:
    def damped(t: float, y: np.ndarray, k: float, c: float) -> np.ndarray:
        return np.array([y[1], -k * y[0] - c * y[1]])

    def damped_columns(t: float, y: np.ndarray) -> np.ndarray:
        assert y.shape == (2, 1)
        return np.vstack([y[1], -4.0 * y[0] - 0.3 * y[1]])

    def crossing(t: float, y: np.ndarray, k: float, c: float) -> float:
        return float(y[0])

    kw = {"rtol": 1e-8, "atol": 1e-10}
    ours, theirs = both(damped, (0.0, 5.0), [1.0, 0.0], args=(4.0, 0.3), events=crossing, **kw)
    same_steps(ours, theirs)
    np.testing.assert_allclose(ours.t_events[0], theirs.t_events[0], rtol=1e-12)
    ours, theirs = both(damped_columns, (0.0, 5.0), [1.0, 0.0], vectorized=True, **kw)
    same_steps(ours, theirs)
    # The step sizes agree to rounding, which the error estimate (a difference of nearly
    # equal sums) amplifies; see test_steps_and_solution_match_scipy.
    np.testing.assert_allclose(ours.y, theirs.y, rtol=0, atol=1e-9)
    r = auv.integrate(oscillator, (0.0, 1.0), [1.0, 0.0], scipy_integrate.RK45)
    assert r.success
    with pytest.raises(ValueError, match="RK45"):
        auv.integrate(oscillator, (0.0, 1.0), [1.0, 0.0], method="LSODA")


def test_array_rtol_and_small_rtol_match_scipy() -> None:
    kw = {"rtol": [1e-6, 1e-9, 1e-6, 1e-9], "atol": 1e-12}
    ours, theirs = both(arenstorf, (0.0, ARENSTORF_T), ARENSTORF_Y0, **kw)
    same_steps(ours, theirs)
    for rtol in (0.0, -1.0, [1e-3, 1e-20]):
        with pytest.warns(UserWarning, match="rtol"):
            ours = auv.integrate(oscillator, (0.0, 1.0), [1.0, 0.0], rtol=rtol)
        with pytest.warns(UserWarning, match="rtol"):
            theirs = scipy_integrate.solve_ivp(oscillator, (0.0, 1.0), [1.0, 0.0], rtol=rtol)
        same_steps(ours, theirs)


def test_ignored_options_warn_as_in_scipy() -> None:
    with pytest.warns(UserWarning, match="`jac`, `min_step`"):
        r = auv.integrate(oscillator, (0.0, 1.0), [1.0, 0.0], jac=None, min_step=1e-3)
    assert r.success


def test_infinite_end_with_a_terminal_event() -> None:
    def ground(t: float, y: np.ndarray) -> float:
        return float(y[0])

    ground.terminal = True  # type: ignore[attr-defined]
    ground.direction = -1  # type: ignore[attr-defined]

    def fall(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -9.81]

    ours, theirs = both(fall, (0.0, np.inf), [10.0, 0.0], events=ground)
    same_steps(ours, theirs)
    assert ours.status == 1
    np.testing.assert_allclose(ours.t_events[0], np.sqrt(20.0 / 9.81), rtol=1e-12)


def test_complex_state_is_accurate() -> None:
    def rotate(t: float, y: np.ndarray) -> np.ndarray:
        return 1j * y

    r = auv.integrate(rotate, (0.0, 3.0), [1.0 + 0.5j], rtol=1e-9, atol=1e-12, dense_output=True)
    assert r.y.dtype == np.complex128 and r.y.shape == (1, r.t.size)
    np.testing.assert_allclose(r.y[0], (1.0 + 0.5j) * np.exp(1j * r.t), rtol=1e-7)
    np.testing.assert_allclose(r.sol(1.5), (1.0 + 0.5j) * np.exp(1.5j), rtol=1e-7)


def test_events_none_and_empty_events_as_in_scipy() -> None:
    ours, theirs = both(oscillator, (0.0, 1.0), [1.0, 0.0])
    assert ours.t_events is None and ours.y_events is None
    assert theirs.t_events is None and theirs.y_events is None

    def never(t: float, y: np.ndarray) -> float:
        return 1.0

    ours, theirs = both(oscillator, (0.0, 1.0), [1.0, 0.0], events=[never])
    assert ours.t_events[0].shape == theirs.t_events[0].shape == (0,)
    assert ours.y_events[0].shape == theirs.y_events[0].shape == (0,)


def test_early_terminal_event_with_t_eval_gives_empty_lists_as_in_scipy() -> None:
    def early(t: float, y: np.ndarray) -> float:
        return t - 0.5

    early.terminal = True  # type: ignore[attr-defined]
    ours, theirs = both(oscillator, (0.0, 2.0), [1.0, 0.0], t_eval=[1.0, 1.5], events=early)
    assert ours.t == theirs.t == [] and ours.y == theirs.y == []
    assert ours.status == theirs.status == 1


def _message(call: Callable[[], Any]) -> tuple[type, str]:
    try:
        call()
    except (ValueError, TypeError) as e:
        return type(e), str(e)
    raise AssertionError("no error")


def _bad_terminal(t: float, y: np.ndarray) -> float:
    return float(y[0])


_bad_terminal.terminal = 2.5  # type: ignore[attr-defined]

FAULTS = {
    "y0 2-D": ((0.0, 1.0), [[1.0, 0.0]], {}),
    "y0 NaN": ((0.0, 1.0), [np.nan, 0.0], {}),
    "t_eval 2-D": ((0.0, 1.0), [1.0, 0.0], {"t_eval": [[0.5]]}),
    "t_eval outside": ((0.0, 1.0), [1.0, 0.0], {"t_eval": [0.5, 2.0]}),
    "t_eval unsorted": ((0.0, 1.0), [1.0, 0.0], {"t_eval": [0.5, 0.2]}),
    "atol shape": ((0.0, 1.0), [1.0, 0.0], {"atol": [1e-6] * 3}),
    "atol negative": ((0.0, 1.0), [1.0, 0.0], {"atol": -1.0}),
    "max_step": ((0.0, 1.0), [1.0, 0.0], {"max_step": 0.0}),
    "first_step negative": ((0.0, 1.0), [1.0, 0.0], {"first_step": -1.0}),
    "first_step too long": ((0.0, 1.0), [1.0, 0.0], {"first_step": 2.0}),
    "args": ((0.0, 1.0), [1.0, 0.0], {"args": 3}),
    "terminal": ((0.0, 1.0), [1.0, 0.0], {"events": _bad_terminal}),
}


@pytest.mark.parametrize("fault", list(FAULTS))
def test_errors_are_scipys_for_the_same_faults(fault: str) -> None:
    span, y0, kw = FAULTS[fault]
    ours = _message(lambda: auv.integrate(oscillator, span, y0, **kw))
    theirs = _message(lambda: scipy_integrate.solve_ivp(oscillator, span, y0, **kw))
    assert ours == theirs
