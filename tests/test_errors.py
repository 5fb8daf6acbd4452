"""Errors of auv: the exception tree, the data the exceptions carry, and bad arguments."""

from __future__ import annotations

from typing import Any, Callable

import auv
import numpy as np
import pytest
from auv import transforms as tf
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

HALF_PI = np.pi / 2
ALLOWED = (auv.AuvError, ValueError, TypeError)

SINGLE = {
    "to_chained": tf.to_chained,
    "from_chained": tf.from_chained,
    "to_power": tf.to_power,
    "from_power": tf.from_power,
}
PAIRED = {"chained_inputs": tf.chained_inputs, "body_inputs": tf.body_inputs}


# ---------------------------------------------------------------------------------------------
# the tree


def test_exception_tree() -> None:
    assert issubclass(auv.AuvError, Exception)
    for cls in (auv.SingularityError, auv.DomainError, auv.IntegrationError):
        assert issubclass(cls, auv.AuvError)
        assert cls.__module__ == "auv"
        assert cls.__doc__
    assert issubclass(auv.DomainError, ValueError)
    assert not issubclass(auv.SingularityError, ValueError)
    assert auv.errors.SingularityError is auv._auv.SingularityError is auv.SingularityError


def test_singularity_kinds_are_stable_snake_case() -> None:
    assert auv.SINGULARITY_KINDS == [
        "pitch_gimbal_lock",
        "cos_psi_cos_theta_zero",
        "rotation_by_pi",
        "steering_jammed",
        "stopped_reference",
        "zeta1_zero",
    ]
    assert auv.SINGULARITY_TOL == 1e-9


# ---------------------------------------------------------------------------------------------
# singularities and domain


def test_gimbal_lock_raises_singularity_error_with_data() -> None:
    q = np.array([1.0, 2.0, 3.0, 0.1, HALF_PI, 0.2])
    with pytest.raises(auv.SingularityError) as info:
        tf.to_chained(q)
    e = info.value
    assert e.kind == "pitch_gimbal_lock"
    assert e.quantity == "cos θ"
    assert abs(e.value) < 1e-15
    assert e.time is None
    assert e.index is None
    assert isinstance(e.state, np.ndarray) and e.state.dtype == np.float64
    assert np.array_equal(e.state, q)
    assert "gimbal lock" in str(e) and "row" not in str(e)


def test_batch_error_names_the_failing_row() -> None:
    q = np.zeros((5, 6))
    q[3, 4] = -HALF_PI
    q[4, 4] = HALF_PI  # a later singular row is not reached
    with pytest.raises(auv.SingularityError) as info:
        tf.to_chained(q)
    assert info.value.index == 3
    assert str(info.value).startswith("row 3: ")
    assert np.array_equal(info.value.state, q[3])


@pytest.mark.parametrize("name", sorted(PAIRED))
def test_input_maps_raise_the_same_singularity(name: str) -> None:
    q = np.zeros((3, 6))
    q[1, 4] = HALF_PI
    with pytest.raises(auv.SingularityError) as info:
        PAIRED[name](q, np.ones((3, 4)))
    assert info.value.kind == "pitch_gimbal_lock" and info.value.index == 1


@pytest.mark.parametrize(
    ("q", "kind"),
    [
        ([0, 0, 0, 0, HALF_PI, 0], "pitch_gimbal_lock"),
        ([0, 0, 0, 0, -HALF_PI, 0], "pitch_gimbal_lock"),
        ([0, 0, 0, 0, 0.3, HALF_PI], "cos_psi_cos_theta_zero"),
        ([0, 0, 0, np.pi, 0, 0], "rotation_by_pi"),
    ],
)
def test_each_singular_set_has_its_kind(q: list[float], kind: str) -> None:
    with pytest.raises(auv.SingularityError) as info:
        tf.to_chained(q)
    assert info.value.kind == kind
    assert info.value.kind in auv.SINGULARITY_KINDS
    assert abs(info.value.value) < auv.SINGULARITY_TOL


@pytest.mark.parametrize(
    ("q", "quantity"), [([0, 0, 0, 0, 0, 2.0], "ψ"), ([0, 0, 0, 0, 2.0, 0], "θ")]
)
def test_outside_the_domain_raises_domain_error(q: list[float], quantity: str) -> None:
    with pytest.raises(auv.DomainError) as info:
        tf.to_chained(q)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, auv.AuvError)
    assert e.quantity == quantity and e.value == 2.0
    assert quantity in e.condition and "π/2" in e.condition
    assert e.map == "chained form (3.23)"
    assert e.index is None


def test_domain_error_is_caught_as_value_error_with_row() -> None:
    q = np.zeros((2, 6))
    q[1, 5] = 2.0
    with pytest.raises(ValueError, match=r"^row 1: .*ψ = 2"):
        tf.to_chained(q)


@settings(max_examples=300)
@given(
    theta=st.sampled_from([HALF_PI, -HALF_PI]),
    offset=st.floats(-1e-9, 1e-9),
    phi=st.floats(-3.0, 3.0),
    psi=st.floats(-1.5, 1.5),
)
def test_near_gimbal_lock_raises_or_is_finite(
    theta: float, offset: float, phi: float, psi: float
) -> None:
    q = [0.0, 0.0, 0.0, phi, theta + offset, psi]
    v = [1.0, 1.0, 1.0, 1.0]
    for f in (tf.to_chained, lambda q: tf.chained_inputs(q, v), lambda q: tf.body_inputs(q, v)):
        try:
            out = f(q)
        except auv.SingularityError as e:
            assert e.kind in ("pitch_gimbal_lock", "cos_psi_cos_theta_zero", "rotation_by_pi")
            assert np.all(np.isfinite(e.state))
        except auv.DomainError:
            pass
        else:
            assert np.all(np.isfinite(out))


# ---------------------------------------------------------------------------------------------
# bad arguments


@pytest.mark.parametrize("name", sorted(SINGLE))
@pytest.mark.parametrize("shape", [(5,), (7,), (3, 5), (2, 3, 6), (), (6, 1), (1, 6, 1)])
def test_wrong_shape_is_a_value_error_naming_the_argument(
    name: str, shape: tuple[int, ...]
) -> None:
    argument = {"to_chained": "q", "from_chained": "x", "to_power": "x", "from_power": "p"}[name]
    with pytest.raises(ValueError, match=rf"^{argument} must have shape \(6,\) or \(N, 6\)"):
        SINGLE[name](np.zeros(shape))


@pytest.mark.parametrize("name", sorted(PAIRED))
@pytest.mark.parametrize(
    ("q_shape", "v_shape"),
    [((6,), (5,)), ((6,), (1, 4)), ((1, 6), (4,)), ((2, 6), (3, 4)), ((2, 5), (2, 4)), ((), (4,))],
)
def test_wrong_or_mismatched_pair_shapes_are_value_errors(
    name: str, q_shape: tuple[int, ...], v_shape: tuple[int, ...]
) -> None:
    with pytest.raises(ValueError, match="must have shape"):
        PAIRED[name](np.zeros(q_shape), np.zeros(v_shape))


def test_ragged_list_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="^q "):
        tf.to_chained([[0, 0, 0, 0, 0, 0], [0, 0, 0]])


@pytest.mark.parametrize(
    "bad",
    [
        "abcdef",
        ["a", "b", "c", "d", "e", "f"],
        ["1", "2", "3", "4", "5", "6"],
        object(),
        None,
        {"q": 1},
        [1j] * 6,
        np.zeros(6, dtype=complex),
        np.array([object()] * 6),
        np.zeros(6, dtype="datetime64[s]"),
    ],
)
def test_non_numeric_is_a_type_error(bad: Any) -> None:
    with pytest.raises(TypeError, match="^q must be a real numeric array-like"):
        tf.to_chained(bad)
    with pytest.raises(TypeError):
        tf.chained_inputs(np.zeros(6), bad)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("name", sorted(SINGLE))
def test_non_finite_is_a_value_error(name: str, bad: float) -> None:
    a = np.zeros((3, 6))
    a[2, 1] = bad
    with pytest.raises(ValueError, match=r"^row 2: .*finite") as info:
        SINGLE[name](a)
    assert not isinstance(info.value, auv.AuvError)
    assert info.value.index == 2  # type: ignore[attr-defined]


@pytest.mark.parametrize("name", sorted(PAIRED))
def test_non_finite_input_vector_is_a_value_error(name: str) -> None:
    with pytest.raises(ValueError, match="finite"):
        PAIRED[name](np.zeros(6), [0.0, np.nan, 0.0, 0.0])


@pytest.mark.parametrize("name", ["to_power", "from_power"])
def test_overflow_is_a_value_error_not_inf(name: str) -> None:
    with pytest.raises(ValueError, match="overflows"):
        SINGLE[name](np.full(6, 1e300))


def test_overflow_in_the_input_map_is_a_value_error_not_nan() -> None:
    q = [0.0, 0.0, 0.0, 0.7, 1.5, 1.5]
    with pytest.raises(ValueError, match="overflows"):
        tf.chained_inputs(q, [1e308, 1e308, -1e308, 1e308])


# ---------------------------------------------------------------------------------------------
# fuzzing: only the documented exception classes, never a crash, a hang or a NaN

DTYPES = st.sampled_from(
    [np.float64, np.float32, np.float16, np.int64, np.int8, np.uint16, np.bool_, np.complex128]
)
SHAPES = st.sampled_from([(), (0,), (4,), (5,), (6,), (0, 6), (1, 6), (3, 6), (3, 4), (2, 2, 6)])


def fuzz_arrays() -> st.SearchStrategy[np.ndarray]:
    return st.tuples(DTYPES, SHAPES).flatmap(
        lambda ds: hnp.arrays(
            ds[0],
            ds[1],
            elements=hnp.from_dtype(np.dtype(ds[0]), allow_nan=True, allow_infinity=True)
            if np.dtype(ds[0]).kind in "fc"
            else None,
        )
    )


EXTREME = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-308, 5e-324, 1e308, -1e308, HALF_PI, np.pi, 1e16]),
)


def extreme_batches() -> st.SearchStrategy[np.ndarray]:
    return st.sampled_from([(6,), (4, 6)]).flatmap(
        lambda s: hnp.arrays(np.float64, s, elements=EXTREME)
    )


def check_outcome(call: Callable[[], object], expected_shape: tuple[int, ...] | None) -> None:
    try:
        out = call()
    except ALLOWED:
        return
    assert isinstance(out, np.ndarray) and out.dtype == np.float64
    assert not np.any(np.isnan(out)) and np.all(np.isfinite(out))
    if expected_shape is not None:
        assert out.shape == expected_shape


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(a=fuzz_arrays(), name=st.sampled_from(sorted(SINGLE)))
def test_fuzz_single_argument_maps(a: np.ndarray, name: str) -> None:
    check_outcome(lambda: SINGLE[name](a), a.shape)


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(a=fuzz_arrays(), b=fuzz_arrays(), name=st.sampled_from(sorted(PAIRED)))
def test_fuzz_paired_maps(a: np.ndarray, b: np.ndarray, name: str) -> None:
    check_outcome(lambda: PAIRED[name](a, b), b.shape)


@settings(max_examples=500, deadline=2000)
@given(a=extreme_batches(), name=st.sampled_from(sorted(SINGLE)))
def test_extreme_magnitudes_single(a: np.ndarray, name: str) -> None:
    check_outcome(lambda: SINGLE[name](a), a.shape)


@settings(max_examples=500, deadline=2000)
@given(q=extreme_batches(), data=st.data(), name=st.sampled_from(sorted(PAIRED)))
def test_extreme_magnitudes_paired(q: np.ndarray, data: st.DataObject, name: str) -> None:
    v = data.draw(hnp.arrays(np.float64, q.shape[:-1] + (4,), elements=EXTREME))
    check_outcome(lambda: PAIRED[name](q, v), v.shape)


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(a=fuzz_arrays(), out=fuzz_arrays(), name=st.sampled_from(sorted(SINGLE)))
def test_fuzz_out(a: np.ndarray, out: np.ndarray, name: str) -> None:
    """Any `out` is written and returned, or refused with a documented exception."""
    try:
        result = SINGLE[name](a, out=out)
    except ALLOWED:
        return
    assert result is out and out.dtype == np.float64 and np.all(np.isfinite(out))
    assert out.shape == a.shape
