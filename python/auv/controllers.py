"""Controllers of chapter 4, as scenario parts validated by the core.

==================================  ==========  =====================================
class                               section     law
==================================  ==========  =====================================
:class:`ApproximateLinearization`   §4.3        eqs. 4.11-4.19 (linearized chained form)
:class:`DynamicFeedbackLinearization`  §4.4     eqs. 4.20-4.34 (compensator ζ₁, ζ₂)
:class:`TimeVaryingPointStabilization` §4.5     eqs. 4.35-4.45 (power form)
==================================  ==========  =====================================

Pass them as ``controller=`` to :func:`auv.make_scenario` or :func:`auv.simulate`.
"""

from __future__ import annotations

from typing import Any, Union

import numpy as np
import numpy.typing as npt

from auv._parts import check, floats

__all__ = [
    "ApproximateLinearization",
    "DynamicFeedbackLinearization",
    "TimeVaryingPointStabilization",
]


class _Controller:
    _kind = ""
    _tracking = True

    def to_dict(self) -> dict[str, Any]:
        """The ``[controller]`` table of a scenario."""
        return {"kind": self._kind, **self._fields()}

    def _fields(self) -> dict[str, Any]:
        raise NotImplementedError

    def _check(self) -> None:
        check("controller", self.to_dict(), tracking=self._tracking)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._fields().items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Controller) and self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]


class ApproximateLinearization(_Controller):
    """Tracking by approximate linearization of the chained form (§4.3, eqs. 4.11-4.19).

    Parameters
    ----------
    poles : array_like, shape (6,), optional
        Real closed-loop poles, ordered ``x1, (x2, x3), (x4, x5), x6`` (eq. 4.19).
    gains : array_like, shape (6,), optional
        The gains ``k1 ... k6`` instead of `poles`.

    Raises
    ------
    ValueError
        Naming the parameter, when neither or both are given or a pole is not stable.

    Examples
    --------
    >>> import auv
    >>> auv.controllers.ApproximateLinearization(poles=[-2.0] * 6).to_dict()["kind"]
    'approximate-linearization'
    """

    _kind = "approximate-linearization"

    def __init__(
        self, poles: npt.ArrayLike | None = None, gains: npt.ArrayLike | None = None
    ) -> None:
        if (poles is None) == (gains is None):
            raise ValueError("poles: give exactly one of poles and gains")
        self.poles = None if poles is None else floats(np.ravel(poles), 6, "poles")
        self.gains = None if gains is None else floats(np.ravel(gains), 6, "gains")
        self._check()

    def _fields(self) -> dict[str, Any]:
        if self.poles is not None:
            return {"poles": self.poles}
        return {"gains": self.gains}


Gains = Union[float, npt.ArrayLike]


def _gains(k: Gains, name: str) -> float | list[float]:
    arr = np.asarray(k, dtype=float)
    if arr.ndim == 0:
        return float(arr)
    return floats(arr.ravel(), 4, name)


class DynamicFeedbackLinearization(_Controller):
    """Tracking by dynamic feedback linearization (§4.4, eqs. 4.20-4.34).

    Parameters
    ----------
    kv : float or array_like, shape (4,)
        Derivative gains, one for all chains ``(x1, x3, x5, x6)`` or one per chain.
    kp : float or array_like, shape (4,)
        Proportional gains, likewise.

    Raises
    ------
    ValueError
        Naming the parameter, for gains that do not give a stable error system.

    Examples
    --------
    >>> import auv
    >>> auv.controllers.DynamicFeedbackLinearization(kv=4.0, kp=4.0).to_dict()["kp"]
    4.0
    """

    _kind = "dynamic-feedback-linearization"

    def __init__(self, kv: Gains, kp: Gains) -> None:
        self.kv = _gains(kv, "kv")
        self.kp = _gains(kp, "kp")
        self._check()

    def _fields(self) -> dict[str, Any]:
        return {"kv": self.kv, "kp": self.kp}


class TimeVaryingPointStabilization(_Controller):
    """Point stabilization by smooth time-varying feedback in power form (§4.5, eqs. 4.35-4.45).

    Parameters
    ----------
    c1 : float
        ``c1 > 0``.
    c2 : float
        ``c2 > 0``.
    epsilon : float
        Linear range ε of the saturation.
    delta : float
        Bound δ of the saturation.
    form : {"corrected", "printed"}, optional
        ``"corrected"`` (default, stabilizing) or ``"printed"`` (eq. 4.40 as printed, which
        diverges).

    Raises
    ------
    ValueError
        Naming the parameter, for an invalid value.

    Examples
    --------
    >>> import auv
    >>> auv.controllers.TimeVaryingPointStabilization(2.0, 2.0, 0.25, 0.5).form
    'corrected'
    """

    _kind = "time-varying-point-stabilization"
    _tracking = False

    def __init__(
        self, c1: float, c2: float, epsilon: float, delta: float, form: str = "corrected"
    ) -> None:
        self.c1 = float(c1)
        self.c2 = float(c2)
        self.epsilon = float(epsilon)
        self.delta = float(delta)
        if form not in ("corrected", "printed"):
            raise ValueError(f"form: must be 'corrected' or 'printed', got {form!r}")
        self.form = str(form)
        self._check()

    def _fields(self) -> dict[str, Any]:
        return {
            "c1": self.c1,
            "c2": self.c2,
            "epsilon": self.epsilon,
            "delta": self.delta,
            "form": self.form,
        }
