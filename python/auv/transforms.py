"""Coordinate and input transformations of the AUV kinematic model.

The chained form of §3.3 (eqs. 3.19-3.25) and the power form of §4.5.2 (eqs. 4.35-4.38) of
Wadoo & Kachroo, *Autonomous Underwater Vehicles: Modeling, Control Design, and Simulation*.

==========================  ========================  ======================
map                         forward                   inverse
==========================  ========================  ======================
state q → chained x (3.23)  :func:`to_chained`        :func:`from_chained`
inputs v → chained u (3.25) :func:`chained_inputs`    :func:`body_inputs`
chained x → power p (4.37)  :func:`to_power`          :func:`from_power`
==========================  ========================  ======================

Conventions: ``q = [x, y, z, φ, θ, ψ]`` (position in North-East-Down, then roll, pitch, yaw),
``R = Rz(ψ) Ry(θ) Rx(φ)``; body inputs ``v = [v_x, ω_x, ω_y, ω_z]``; power-form coordinates
``p = [y1, y2, y3, y4, z1, z2]``.

Every function takes one vector (shape ``(6,)``, or ``(4,)`` for inputs) or a batch of them,
one per row (shape ``(N, 6)``, ``(N, 4)``), as any array-like numpy converts to float64 (lists,
integer arrays, strided views, Fortran order), and returns a new float64 array of the same
shape, or writes into ``out=`` (a C-contiguous float64 array of that shape, not sharing memory
with an input) and returns it. A batch is computed in one call in Rust, without holding the GIL
for large batches.

Errors
------
A state at a singularity raises :class:`auv.SingularityError`, a state outside the domain of
the chained form :class:`auv.DomainError`; for a batch, the message and the attribute
``index`` give the failing row. A wrong shape or a non-finite value raises :class:`ValueError`,
a non-numeric argument :class:`TypeError`. An ``out`` of another shape or layout, read-only or
sharing memory with an input raises ``ValueError``, of another dtype ``TypeError``. No function
returns NaN or infinity.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from auv import _auv

__all__ = [
    "body_inputs",
    "chained_inputs",
    "from_chained",
    "from_power",
    "to_chained",
    "to_power",
]


def to_chained(
    q: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Chained coordinates of a configuration (eq. 3.23).

    .. code-block:: text

        x1 = x,  x2 = tan ψ,  x3 = y,  x4 = −tan θ / cos ψ,  x5 = z,
        x6 = (r32 − r23) / (1 + tr R),   R = Rz(ψ) Ry(θ) Rx(φ)

    Parameters
    ----------
    q : array_like, shape (6,) or (N, 6)
        Configuration ``[x, y, z, φ, θ, ψ]`` (angles in radians), or one per row.
    out : numpy.ndarray of float64, optional
        An array of the result's shape, C-contiguous, that receives the result instead of a
        new array (and is returned), as numpy's ``out=``; it must not share memory with an
        input. After an error its contents are unspecified.

    Returns
    -------
    x : numpy.ndarray of float64, same shape as `q`
        Chained coordinates ``[x1, ..., x6]``.

    Raises
    ------
    auv.SingularityError
        At ``cos θ = 0`` (kind ``"pitch_gimbal_lock"``), ``cos ψ cos θ = 0``
        (``"cos_psi_cos_theta_zero"``) or ``1 + tr R = 0`` (``"rotation_by_pi"``).
    auv.DomainError
        When ``cos θ < 0`` or ``cos ψ < 0``: the map is a diffeomorphism only on
        ``|θ| < π/2, |ψ| < π/2``.
    ValueError
        For a wrong shape or a non-finite component.
    TypeError
        For a non-numeric argument.

    See Also
    --------
    from_chained : the exact inverse.

    Notes
    -----
    ``x6`` is evaluated in the closed form ``tan(φ/2 − atan(tan(ψ/2) tan(θ/2)))``, the first
    component of the Gibbs vector of R, equal to ``(r32 − r23)/(1 + tr R)``.

    Examples
    --------
    >>> import numpy as np
    >>> from auv.transforms import to_chained
    >>> x = to_chained([1.0, 2.0, 3.0, 0.0, 0.0, np.pi / 4])
    >>> bool(np.isclose(x[1], 1.0))  # x2 = tan ψ
    True
    >>> to_chained(np.zeros((2, 6))).shape
    (2, 6)
    """
    if out is None:  # without the keyword: its parsing has a cost
        return _auv.to_chained(q)
    return _auv.to_chained(q, out=out)


def from_chained(
    x: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Configuration of chained coordinates: the exact inverse of eq. (3.23).

    .. code-block:: text

        ψ = atan x2,  θ = atan(−x4 cos ψ),  φ = 2 atan x6 + 2 atan(tan(ψ/2) tan(θ/2))

    with φ wrapped to (−π, π]. Defined for every finite `x`.

    Parameters
    ----------
    x : array_like, shape (6,) or (N, 6)
        Chained coordinates, or one set per row.
    out : numpy.ndarray of float64, optional
        An array of the result's shape, C-contiguous, that receives the result instead of a
        new array (and is returned), as numpy's ``out=``; it must not share memory with an
        input. After an error its contents are unspecified.

    Returns
    -------
    q : numpy.ndarray of float64, same shape as `x`
        Configuration ``[x, y, z, φ, θ, ψ]`` with ``|θ|, |ψ| < π/2``.

    Raises
    ------
    ValueError
        For a wrong shape or a non-finite component.
    TypeError
        For a non-numeric argument.

    See Also
    --------
    to_chained : the forward map.

    Examples
    --------
    >>> import numpy as np
    >>> from auv.transforms import from_chained, to_chained
    >>> q = np.array([1.0, -2.0, 3.0, 0.3, -0.4, 0.5])
    >>> bool(np.allclose(from_chained(to_chained(q)), q, rtol=0, atol=1e-14))
    True
    """
    if out is None:  # without the keyword: its parsing has a cost
        return _auv.from_chained(x)
    return _auv.from_chained(x, out=out)


def chained_inputs(
    q: npt.ArrayLike, v: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Chained inputs of body inputs: ``u = F(q) v`` (eq. 3.25, corrected).

    ``u`` is the time derivative of the chained coordinates ``x = T(q)`` (eq. 3.23) along the
    kinematics ``q̇ = G(q) v``, so ``F(q) = ∂T/∂q · G(q)``; at ``q = 0``,
    ``F = [[1, 0, 0, 0], [0, 0, 0, 1], [0, 0, −1, 0], [0, 1/2, 0, 0]]``.

    Parameters
    ----------
    q : array_like, shape (6,) or (N, 6)
        Configuration ``[x, y, z, φ, θ, ψ]``, or one per row.
    v : array_like, shape (4,) or (N, 4)
        Body inputs ``[v_x, ω_x, ω_y, ω_z]`` (surge speed and body angular rates); a batch when
        `q` is a batch, with the same number of rows.
    out : numpy.ndarray of float64, optional
        An array of the result's shape, C-contiguous, that receives the result instead of a
        new array (and is returned), as numpy's ``out=``; it must not share memory with an
        input. After an error its contents are unspecified.

    Returns
    -------
    u : numpy.ndarray of float64, same shape as `v`
        Chained inputs ``[u1, u2, u3, u4]`` of the chained system (3.24).

    Raises
    ------
    auv.SingularityError, auv.DomainError
        When `q` is outside the domain of the chained form; see :func:`to_chained`.
    ValueError
        For wrong or mismatched shapes, a non-finite component, or a result that overflows
        float64.
    TypeError
        For a non-numeric argument.

    See Also
    --------
    body_inputs : the inverse map.

    Notes
    -----
    The printed eq. (3.25) has three misprints; this is the corrected map (see
    ``docs/errata.md`` of the repository).

    Examples
    --------
    >>> import numpy as np
    >>> from auv.transforms import chained_inputs
    >>> chained_inputs(np.zeros(6), [1.0, 0.0, 0.0, 0.0])
    array([1., 0., 0., 0.])
    """
    if out is None:  # without the keyword: its parsing has a cost
        return _auv.chained_inputs(q, v)
    return _auv.chained_inputs(q, v, out=out)


def body_inputs(
    q: npt.ArrayLike, u: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Body inputs producing given chained inputs: ``v = F(q)⁻¹ u`` (inverse of eq. 3.25).

    Parameters
    ----------
    q : array_like, shape (6,) or (N, 6)
        Configuration ``[x, y, z, φ, θ, ψ]``, or one per row.
    u : array_like, shape (4,) or (N, 4)
        Chained inputs ``[u1, u2, u3, u4]``; a batch when `q` is a batch, with the same number
        of rows.
    out : numpy.ndarray of float64, optional
        An array of the result's shape, C-contiguous, that receives the result instead of a
        new array (and is returned), as numpy's ``out=``; it must not share memory with an
        input. After an error its contents are unspecified.

    Returns
    -------
    v : numpy.ndarray of float64, same shape as `u`
        Body inputs ``[v_x, ω_x, ω_y, ω_z]``.

    Raises
    ------
    auv.SingularityError, auv.DomainError
        When `q` is outside the domain of the chained form; see :func:`to_chained`.
    ValueError
        For wrong or mismatched shapes, a non-finite component, or a result that overflows
        float64.
    TypeError
        For a non-numeric argument.

    See Also
    --------
    chained_inputs : the forward map.

    Examples
    --------
    >>> import numpy as np
    >>> from auv.transforms import body_inputs, chained_inputs
    >>> q = np.array([0.0, 0.0, 0.0, 0.2, -0.3, 0.4])
    >>> v = np.array([1.0, 0.1, -0.2, 0.3])
    >>> bool(np.allclose(body_inputs(q, chained_inputs(q, v)), v, rtol=0, atol=1e-14))
    True
    """
    if out is None:  # without the keyword: its parsing has a cost
        return _auv.body_inputs(q, u)
    return _auv.body_inputs(q, u, out=out)


def to_power(
    x: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Power-form coordinates of chained coordinates (eq. 4.37).

    .. code-block:: text

        y1 = x1,  y2 = x2,  y3 = x4,  y4 = x6,  z1 = x1 x2 − x3,  z2 = x1 x4 − x5

    stored as ``p = [y1, y2, y3, y4, z1, z2]`` (the book's ``z3 = x6`` repeats ``y4`` and is
    not stored).

    Parameters
    ----------
    x : array_like, shape (6,) or (N, 6)
        Chained coordinates, or one set per row.
    out : numpy.ndarray of float64, optional
        An array of the result's shape, C-contiguous, that receives the result instead of a
        new array (and is returned), as numpy's ``out=``; it must not share memory with an
        input. After an error its contents are unspecified.

    Returns
    -------
    p : numpy.ndarray of float64, same shape as `x`
        Power-form coordinates ``[y1, y2, y3, y4, z1, z2]`` of the system (4.38).

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite component, or a result that overflows float64.
    TypeError
        For a non-numeric argument.

    See Also
    --------
    from_power : the inverse map.

    Examples
    --------
    >>> from auv.transforms import to_power
    >>> to_power([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    array([ 1.,  2.,  4.,  6., -1., -1.])
    """
    if out is None:  # without the keyword: its parsing has a cost
        return _auv.to_power(x)
    return _auv.to_power(x, out=out)


def from_power(
    p: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Chained coordinates of power-form coordinates (the inverse of eq. 4.37).

    .. code-block:: text

        x = [y1, y2, y1 y2 − z1, y3, y1 y3 − z2, y4]

    Parameters
    ----------
    p : array_like, shape (6,) or (N, 6)
        Power-form coordinates ``[y1, y2, y3, y4, z1, z2]``, or one set per row.
    out : numpy.ndarray of float64, optional
        An array of the result's shape, C-contiguous, that receives the result instead of a
        new array (and is returned), as numpy's ``out=``; it must not share memory with an
        input. After an error its contents are unspecified.

    Returns
    -------
    x : numpy.ndarray of float64, same shape as `p`
        Chained coordinates.

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite component, or a result that overflows float64.
    TypeError
        For a non-numeric argument.

    See Also
    --------
    to_power : the forward map.

    Examples
    --------
    >>> from auv.transforms import from_power, to_power
    >>> from_power(to_power([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]))
    array([1., 2., 3., 4., 5., 6.])
    """
    if out is None:  # without the keyword: its parsing has a cost
        return _auv.from_power(p)
    return _auv.from_power(p, out=out)
