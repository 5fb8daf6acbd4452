"""auv.transforms: closed forms, round trips, batches and accepted array layouts."""

from __future__ import annotations

import auv
import numpy as np
import pytest
from auv import transforms as tf
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

# ---------------------------------------------------------------------------------------------
# numpy references, written from the book's formulas and independent of the Rust code


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation(phi: float, theta: float, psi: float) -> np.ndarray:
    """R = Rz(ψ) Ry(θ) Rx(φ), body to world."""
    return rot_z(psi) @ rot_y(theta) @ rot_x(phi)


def chained_reference(q: np.ndarray) -> np.ndarray:
    """Eq. (3.23) as printed, with x6 = (r32 − r23)/(1 + tr R) from the rotation matrix."""
    x, y, z, phi, theta, psi = q
    r = rotation(phi, theta, psi)
    x6 = (r[2, 1] - r[1, 2]) / (1.0 + np.trace(r))
    return np.array([x, np.tan(psi), y, -np.tan(theta) / np.cos(psi), z, x6])


def kinematics(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """q̇ = G(q) v of the kinematic AUV: surge speed v_x and body rates ω."""
    _, _, _, phi, theta, psi = q
    vx, wx, wy, wz = v
    pos = rotation(phi, theta, psi)[:, 0] * vx
    sf, cf, tt, ct = np.sin(phi), np.cos(phi), np.tan(theta), np.cos(theta)
    euler = [wx + sf * tt * wy + cf * tt * wz, cf * wy - sf * wz, (sf * wy + cf * wz) / ct]
    return np.concatenate([pos, euler])


# Column bounds of configurations well inside the domain of the chained form: with
# |θ|, |ψ| ≤ 1.2 the rotation by π (φ = π + 2 atan(tan(ψ/2) tan(θ/2))) needs |φ| > 1.9.
Q_SCALE = np.array([100.0, 100.0, 100.0, 1.8, 1.2, 1.2])


def unit_batches(columns: int, max_rows: int = 8) -> st.SearchStrategy[np.ndarray]:
    """Batches of shape (N, columns), 1 ≤ N ≤ max_rows, entries in [-1, 1]."""
    return st.integers(1, max_rows).flatmap(
        lambda n: hnp.arrays(np.float64, (n, columns), elements=st.floats(-1.0, 1.0))
    )


def configurations(max_rows: int = 8) -> st.SearchStrategy[np.ndarray]:
    """Batches of q with |φ| ≤ 1.8, |θ|, |ψ| ≤ 1.2 and |position| ≤ 100."""
    return unit_batches(6, max_rows).map(lambda a: a * Q_SCALE)


def wrapped(angle: np.ndarray) -> np.ndarray:
    """Angle difference wrapped to [−π, π)."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


# ---------------------------------------------------------------------------------------------
# closed forms

Q_SAMPLES = np.array(
    [
        [1.0, -2.0, 3.0, 0.3, -0.4, 0.5],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-5.0, 7.0, 0.5, -2.5, 1.2, -1.1],
        [0.1, 0.2, 0.3, 3.0, 0.01, 0.02],
    ]
)


def test_origin_maps_to_zero() -> None:
    assert np.array_equal(tf.to_chained(np.zeros(6)), np.zeros(6))
    assert np.array_equal(tf.from_chained(np.zeros(6)), np.zeros(6))
    assert np.array_equal(tf.to_power(np.zeros(6)), np.zeros(6))


@pytest.mark.parametrize("q", Q_SAMPLES)
def test_to_chained_matches_printed_closed_form(q: np.ndarray) -> None:
    x = tf.to_chained(q)
    assert x.dtype == np.float64 and x.shape == (6,)
    np.testing.assert_allclose(x, chained_reference(q), rtol=1e-13, atol=1e-14)
    # the components one by one, as in eq. (3.23)
    assert x[0] == q[0] and x[2] == q[1] and x[4] == q[2]
    assert x[1] == pytest.approx(np.tan(q[5]), rel=1e-14)
    assert x[3] == pytest.approx(-np.tan(q[4]) / np.cos(q[5]), rel=1e-14)


def test_input_map_at_origin_is_the_printed_matrix() -> None:
    expected = np.array([[1, 0, 0, 0], [0, 0, 0, 1], [0, 0, -1, 0], [0, 0.5, 0, 0]], float)
    columns = np.stack([tf.chained_inputs(np.zeros(6), e) for e in np.eye(4)], axis=1)
    np.testing.assert_allclose(columns, expected, atol=1e-15)
    # the batch call builds the same matrix from the unit inputs, one per row
    rows = tf.chained_inputs(np.zeros((4, 6)), np.eye(4))
    np.testing.assert_allclose(rows.T, expected, atol=1e-15)


@pytest.mark.parametrize("q", Q_SAMPLES)
def test_chained_inputs_are_the_time_derivative_of_the_chained_form(q: np.ndarray) -> None:
    """u = d/dt T(q) along q̇ = G(q) v, by central differences of the numpy reference."""
    v = np.array([1.5, -0.3, 0.2, 0.7])
    qdot = kinematics(q, v)
    h = 1e-6
    fd = (chained_reference(q + h * qdot) - chained_reference(q - h * qdot)) / (2 * h)
    u = tf.chained_inputs(q, v)
    chained = np.array([u[0], u[1], u[0] * tf.to_chained(q)[1], u[2], 0.0, u[3]])
    chained[4] = u[0] * tf.to_chained(q)[3]
    np.testing.assert_allclose(chained, fd, rtol=1e-6, atol=1e-6)


def test_to_power_closed_form() -> None:
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    expected = [1.0, 2.0, 4.0, 6.0, 1.0 * 2.0 - 3.0, 1.0 * 4.0 - 5.0]
    assert np.array_equal(tf.to_power(x), expected)
    assert np.array_equal(tf.from_power(expected), x)


# ---------------------------------------------------------------------------------------------
# round trips


@settings(max_examples=200)
@given(configurations())
def test_round_trip_q_x_q(q: np.ndarray) -> None:
    x = tf.to_chained(q)
    back = tf.from_chained(x)
    np.testing.assert_array_equal(back[:, :3], q[:, :3])
    err = np.abs(wrapped(back[:, 3:] - q[:, 3:]))
    assert err.max() <= 1e-12 * (1.0 + np.abs(x[:, 5]).max())


@settings(max_examples=200)
@given(unit_batches(6).map(lambda a: 10.0 * a))
def test_round_trip_x_q_x(x: np.ndarray) -> None:
    q = tf.from_chained(x)
    assert np.all(np.abs(q[:, 4:]) < np.pi / 2) and np.all(np.abs(q[:, 3]) <= np.pi)
    np.testing.assert_allclose(tf.to_chained(q), x, rtol=1e-12, atol=1e-12)


@settings(max_examples=200)
@given(
    configurations().flatmap(
        lambda q: st.tuples(
            st.just(q), hnp.arrays(np.float64, (len(q), 4), elements=st.floats(-10.0, 10.0))
        )
    )
)
def test_round_trip_v_u_v(qv: tuple[np.ndarray, np.ndarray]) -> None:
    q, v = qv
    u = tf.chained_inputs(q, v)
    back = tf.body_inputs(q, u)
    scale = 1.0 + np.abs(u).max(axis=1, keepdims=True) + np.abs(v).max(axis=1, keepdims=True)
    assert np.all(np.abs(back - v) <= 1e-12 * scale)


@settings(max_examples=200)
@given(unit_batches(6).map(lambda a: 10.0 * a))
def test_round_trip_x_p_x(x: np.ndarray) -> None:
    np.testing.assert_allclose(tf.from_power(tf.to_power(x)), x, rtol=0, atol=1e-12)
    p = x  # any p is a valid power-form point
    np.testing.assert_allclose(tf.to_power(tf.from_power(p)), p, rtol=0, atol=1e-12)


# ---------------------------------------------------------------------------------------------
# batches and array layouts

SINGLE = {
    "to_chained": tf.to_chained,
    "from_chained": tf.from_chained,
    "to_power": tf.to_power,
    "from_power": tf.from_power,
}
PAIRED = {"chained_inputs": tf.chained_inputs, "body_inputs": tf.body_inputs}


@pytest.mark.parametrize("name", sorted(SINGLE))
@given(q=configurations(max_rows=16))
def test_batch_equals_row_by_row_exactly(name: str, q: np.ndarray) -> None:
    f = SINGLE[name]
    batch = f(q)
    assert batch.shape == q.shape and batch.dtype == np.float64
    assert np.array_equal(batch, np.stack([f(row) for row in q]))


@pytest.mark.parametrize("name", sorted(PAIRED))
@given(q=configurations(max_rows=16))
def test_paired_batch_equals_row_by_row_exactly(name: str, q: np.ndarray) -> None:
    f = PAIRED[name]
    v = np.linspace(-1.0, 1.0, 4 * len(q)).reshape(len(q), 4)
    batch = f(q, v)
    assert batch.shape == v.shape
    assert np.array_equal(batch, np.stack([f(a, b) for a, b in zip(q, v)]))


def test_large_batch_released_gil_path_matches_small_calls() -> None:
    rng = np.random.default_rng(7)
    q = rng.uniform(-1.0, 1.0, (5000, 6)) * Q_SCALE
    v = rng.uniform(-1.0, 1.0, (5000, 4))
    x = tf.to_chained(q)
    assert np.array_equal(x[1234], tf.to_chained(q[1234]))
    u = tf.chained_inputs(q, v)
    assert np.array_equal(u[4321], tf.chained_inputs(q[4321], v[4321]))
    np.testing.assert_allclose(tf.body_inputs(q, u), v, atol=1e-9)


def test_empty_batch_gives_empty_batch() -> None:
    assert tf.to_chained(np.zeros((0, 6))).shape == (0, 6)
    assert tf.body_inputs(np.zeros((0, 6)), np.zeros((0, 4))).shape == (0, 4)


def layouts() -> dict[str, np.ndarray]:
    base = Q_SAMPLES
    big = np.zeros((8, 12))
    big[::2, :6] = base
    wide = np.zeros((4, 18))
    wide[:, ::3] = base
    readonly = base.copy()
    readonly.flags.writeable = False
    return {
        "every other row": big[::2, :6],
        "column slice of a wider array": big[::2][:, ::1][:, :6],
        "column stride 3": wide[:, ::3],
        "Fortran order": np.asfortranarray(base),
        "reversed rows": base[::-1],
        "read-only": readonly,
        "float32": base.astype(np.float32).astype(np.float64),
        "big-endian": base.astype(">f8"),
        "list of lists": base.tolist(),
    }


@pytest.mark.parametrize("layout", sorted(layouts()))
def test_strided_and_foreign_layouts_are_accepted(layout: str) -> None:
    a = layouts()[layout]
    expected = tf.to_chained(np.ascontiguousarray(np.asarray(a, dtype=np.float64)))
    assert np.array_equal(tf.to_chained(a), expected)
    assert np.array_equal(tf.to_power(a), tf.to_power(np.asarray(a, dtype=np.float64)))


def test_strided_single_vector_and_input_pairs() -> None:
    big = np.arange(24, dtype=np.float64) / 100.0
    q = big[::4]  # shape (6,), stride 4
    assert not q.flags.c_contiguous
    assert np.array_equal(tf.to_chained(q), tf.to_chained(q.copy()))
    v = np.asfortranarray(np.ones((6, 4)))[:, ::-1]
    qs = np.tile(q, (6, 1))
    assert np.array_equal(tf.chained_inputs(qs, v), tf.chained_inputs(qs, v.copy()))


def test_integer_and_bool_arrays_and_lists_are_converted() -> None:
    assert np.array_equal(tf.to_chained(np.zeros((3, 6), dtype=np.int64)), np.zeros((3, 6)))
    assert np.array_equal(tf.to_power([1, 2, 3, 4, 5, 6]), [1.0, 2.0, 4.0, 6.0, -1.0, -1.0])
    assert np.array_equal(tf.from_power(np.ones(6, dtype=bool)), [1, 1, 0, 1, 0, 1])
    assert tf.chained_inputs([0] * 6, (1, 0, 0, 0)).tolist() == [1.0, 0.0, 0.0, 0.0]
    assert tf.to_chained(np.zeros(6, dtype=np.uint8)).dtype == np.float64


def test_inputs_are_not_modified_and_outputs_are_new_arrays() -> None:
    q = Q_SAMPLES.copy()
    x = tf.to_chained(q)
    assert np.array_equal(q, Q_SAMPLES)
    assert not np.shares_memory(x, q)
    assert x.flags.c_contiguous and x.flags.writeable


def test_keyword_arguments() -> None:
    assert np.array_equal(tf.to_chained(q=np.zeros(6)), np.zeros(6))
    assert np.array_equal(
        tf.body_inputs(q=np.zeros(6), u=np.zeros(4)), auv._auv.body_inputs(np.zeros(6), u=[0] * 4)
    )


@pytest.mark.parametrize("q", Q_SAMPLES)
def test_round_trip_of_the_samples_including_roll_near_pi(q: np.ndarray) -> None:
    back = tf.from_chained(tf.to_chained(q))
    assert np.abs(wrapped(back - q)).max() <= 1e-12


# ---------------------------------------------------------------------------------------------
# out=


def _arguments(name: str, q: np.ndarray) -> tuple[np.ndarray, ...]:
    """The arguments of the map `name` for the configurations `q` (one or a batch)."""
    if name in PAIRED:
        v = np.linspace(-1.0, 1.0, 4 * q.size // 6).reshape(q.shape[:-1] + (4,))
        return (q, v)
    return (tf.to_chained(q),) if name in ("from_chained", "to_power") else (q,)


ALL_MAPS = {**SINGLE, **PAIRED}


@pytest.mark.parametrize("name", sorted(ALL_MAPS))
@pytest.mark.parametrize("rows", [None, 0, 3, 40_000])
def test_out_receives_the_result_and_is_returned(name: str, rows: int | None) -> None:
    rng = np.random.default_rng(11)
    q = rng.uniform(-1.0, 1.0, (6,) if rows is None else (rows, 6)) * Q_SCALE
    f = ALL_MAPS[name]
    args = _arguments(name, q)
    expected = f(*args)
    out = np.full_like(expected, np.nan)
    assert f(*args, out=out) is out
    assert np.array_equal(out, expected)
    # A strided argument (the general path) writes into out as well.
    strided = tuple(np.asfortranarray(a) for a in args)
    out2 = np.full_like(expected, np.nan)
    assert f(*strided, out=out2) is out2 and np.array_equal(out2, expected)


@pytest.mark.parametrize("name", sorted(ALL_MAPS))
def test_a_wrong_out_is_refused_before_anything_is_written(name: str) -> None:
    f = ALL_MAPS[name]
    args = _arguments(name, Q_SAMPLES)
    m = f(*args).shape[1]
    wrong_shape = np.zeros((len(Q_SAMPLES) + 1, m))
    with pytest.raises(
        ValueError, match=r"out has shape \(5, \d\), the result has shape \(4, \d\)"
    ):
        f(*args, out=wrong_shape)
    with pytest.raises(
        ValueError, match=rf"out has shape \(1, {m}\), the result has shape \({m},\)"
    ):
        f(*(a[0] for a in args), out=np.zeros((1, m)))
    with pytest.raises(TypeError, match="out must be a numpy array of float64, got .*float32"):
        f(*args, out=np.zeros((len(Q_SAMPLES), m), dtype=np.float32))
    with pytest.raises(
        TypeError, match="out must be a numpy array of float64, got a <class 'list'>"
    ):
        f(*args, out=[[0.0] * m] * len(Q_SAMPLES))
    fortran = np.asfortranarray(np.zeros((len(Q_SAMPLES), m)))
    with pytest.raises(ValueError, match="out must be C-contiguous"):
        f(*args, out=fortran)
    readonly = np.zeros((len(Q_SAMPLES), m))
    readonly.flags.writeable = False
    with pytest.raises(ValueError, match="out is read-only"):
        f(*args, out=readonly)
    assert not fortran.any() and not readonly.any()


def test_out_sharing_memory_with_an_input_is_refused() -> None:
    q = Q_SAMPLES.copy()
    with pytest.raises(ValueError, match="out shares memory with an input"):
        tf.to_chained(q, out=q)
    assert np.array_equal(q, Q_SAMPLES)
    x = tf.to_chained(q)
    with pytest.raises(ValueError, match="out shares memory with an input"):
        tf.from_chained(x, out=x)
    v = np.zeros((len(q), 4))
    with pytest.raises(ValueError, match="out shares memory with an input"):
        tf.chained_inputs(q, v, out=v)


def test_a_failing_row_with_out_raises_as_without() -> None:
    q = np.tile(Q_SAMPLES[0], (50_000, 1))
    q[30_000, 4] = np.pi / 2
    out = np.zeros_like(q)
    with pytest.raises(auv.SingularityError) as info:
        tf.to_chained(q, out=out)
    assert info.value.index == 30_000
    assert np.array_equal(out[:1000], np.tile(tf.to_chained(Q_SAMPLES[0]), (1000, 1)))


@pytest.mark.parametrize("bad", [[49_999], [45_000, 20_000], [1_000, 49_000], [8_191, 8_192]])
def test_a_parallel_batch_names_its_first_failing_row(bad: list[int]) -> None:
    q = np.tile(Q_SAMPLES[0], (50_000, 1))
    q[bad, 4] = np.pi / 2
    for f in (tf.to_chained, lambda q: tf.chained_inputs(q, np.ones((len(q), 4)))):
        with pytest.raises(auv.SingularityError) as info:
            f(q)
        assert info.value.index == min(bad)
