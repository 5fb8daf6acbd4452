"""Controllers of chapters 4-6, as scenario parts validated by the core.

=====================================  ==========  =====================================
class                                  section     law
=====================================  ==========  =====================================
:class:`ApproximateLinearization`      §4.3        eqs. 4.11-4.19 (linearized chained form)
:class:`DynamicFeedbackLinearization`  §4.4        eqs. 4.20-4.34 (compensator ζ₁, ζ₂)
:class:`TimeVaryingPointStabilization` §4.5        eqs. 4.35-4.45 (power form)
:class:`Backstepping`                  §5.2, §6.2  eqs. 5.23-5.39, 6.28-6.64 (reduced dynamics)
:class:`Redesign`                      §6.1        eqs. 6.9-6.25, well-posed (a bound, not a law)
=====================================  ==========  =====================================

A :class:`Redesign` passed as ``redesign=`` to the two chapter-4 laws that admit one, or as
``matched=``/``unmatched=`` to :class:`Backstepping`, adds the Lyapunov-redesign term for input
uncertainties ``‖θ‖ <= rho + kappa0 ‖v‖``; the uncertainty itself is part of the scenario
(``uncertainty=`` of :func:`auv.make_scenario`).

Pass them as ``controller=`` to :func:`auv.make_scenario` or :func:`auv.simulate`.
"""

from __future__ import annotations

from typing import Any, Union

import numpy as np
import numpy.typing as npt

from auv._parts import check, floats

__all__ = [
    "ApproximateLinearization",
    "Backstepping",
    "DynamicFeedbackLinearization",
    "Redesign",
    "TimeVaryingPointStabilization",
]


class _Controller:
    _kind = ""
    _tracking = True
    _model: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``[controller]`` table of a scenario."""
        return {"kind": self._kind, **self._fields()}

    def _fields(self) -> dict[str, Any]:
        raise NotImplementedError

    def _check(self) -> None:
        check("controller", self.to_dict(), tracking=self._tracking, model=self._model)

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
    redesign : Redesign, optional
        Lyapunov redesign for an error on the chained inputs u2, u3 (the error dynamics are
        exactly linear, so the ultimate bound ``sqrt(lmax * 0.3003 eps / lmin)`` is proved).
    speed_bounds : (float, float), optional
        ``(min, max)`` in m/s at which the compensator ζ₁, the commanded speed along x, stops
        integrating (anti-windup; the lateral chains stay exactly linear). By default the
        book's unbounded law, except on the actuated REMUS 100, where the bounds are half the
        reference's slowest speed along x and the vehicle's top speed plus the current along
        x (docs/remus100.md); ``Scenario.speed_bounds`` gives those a run applies.

    Raises
    ------
    ValueError
        Naming the parameter, for gains that do not give a stable error system or bounds
        that are not ``0 <= min < max``, both finite.

    Examples
    --------
    >>> import auv
    >>> auv.controllers.DynamicFeedbackLinearization(kv=4.0, kp=4.0).to_dict()["kp"]
    4.0
    """

    _kind = "dynamic-feedback-linearization"

    def __init__(
        self,
        kv: Gains,
        kp: Gains,
        redesign: Redesign | None = None,
        speed_bounds: npt.ArrayLike | None = None,
    ) -> None:
        self.kv = _gains(kv, "kv")
        self.kp = _gains(kp, "kp")
        self.redesign = _redesign(redesign, "redesign")
        self.speed_bounds = (
            None if speed_bounds is None else floats(np.ravel(speed_bounds), 2, "speed_bounds")
        )
        self._check()

    def _fields(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kv": self.kv, "kp": self.kp}
        if self.redesign is not None:
            out["redesign"] = self.redesign.to_dict()
        if self.speed_bounds is not None:
            out["speed_bounds"] = self.speed_bounds
        return out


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
    redesign : Redesign, optional
        Lyapunov redesign (§6.1) for an error on the chained inputs.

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
        self,
        c1: float,
        c2: float,
        epsilon: float,
        delta: float,
        form: str = "corrected",
        redesign: Redesign | None = None,
    ) -> None:
        self.c1 = float(c1)
        self.c2 = float(c2)
        self.epsilon = float(epsilon)
        self.delta = float(delta)
        if form not in ("corrected", "printed"):
            raise ValueError(f"form: must be 'corrected' or 'printed', got {form!r}")
        self.form = str(form)
        self.redesign = _redesign(redesign, "redesign")
        self._check()

    def _fields(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "c1": self.c1,
            "c2": self.c2,
            "epsilon": self.epsilon,
            "delta": self.delta,
            "form": self.form,
        }
        if self.redesign is not None:
            out["redesign"] = self.redesign.to_dict()
        return out


class Redesign:
    """The bound and smoothing of a Lyapunov redesign (§6.1.2, eq. 6.10 made well-posed).

    The uncertainty is assumed bounded by ``‖θ‖ <= rho + kappa0 ‖v‖``; the redesign term
    ``v = -(eta/(1-kappa0)) eta w / sqrt(eta² ‖w‖² + epsilon²)`` then keeps its contribution to
    the Lyapunov derivative below ``0.3003 epsilon``.

    Parameters
    ----------
    rho : float
        ``rho >= 0``, the bound on the uncertainty.
    epsilon : float
        ``epsilon > 0``, the smoothing.
    kappa0 : float, optional
        ``0 <= kappa0 < 1`` (default 0). The book's ``kappa = y1²`` (eq. 6.15) is ill-posed.

    Raises
    ------
    ValueError
        Naming the parameter, for an invalid value.

    Examples
    --------
    >>> import auv
    >>> auv.controllers.Redesign(rho=0.7, epsilon=0.1).to_dict()
    {'rho': 0.7, 'kappa0': 0.0, 'epsilon': 0.1}
    """

    def __init__(self, rho: float, epsilon: float, kappa0: float = 0.0) -> None:
        self.rho = float(rho)
        self.kappa0 = float(kappa0)
        self.epsilon = float(epsilon)
        controller = {
            "kind": "time-varying-point-stabilization",
            "c1": 1.0,
            "c2": 1.0,
            "epsilon": 0.25,
            "delta": 0.5,
            "redesign": self.to_dict(),
        }
        try:
            check("controller", controller, tracking=False)
        except ValueError as e:
            raise ValueError(str(e).removeprefix("redesign.")) from None

    def to_dict(self) -> dict[str, Any]:
        """The ``[controller.redesign]`` (or ``matched``/``unmatched``) table."""
        return {"rho": self.rho, "kappa0": self.kappa0, "epsilon": self.epsilon}

    def __repr__(self) -> str:
        return f"Redesign(rho={self.rho!r}, epsilon={self.epsilon!r}, kappa0={self.kappa0!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Redesign) and self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]


def _redesign(r: Redesign | None, name: str) -> Redesign | None:
    if r is None or isinstance(r, Redesign):
        return r
    raise TypeError(f"{name} must be an auv.controllers.Redesign or None, got {type(r).__name__}")


class Backstepping(_Controller):
    """Backstepping on the reduced dynamic model ``M u̇ = ū`` (§5.2.4, eqs. 5.23-5.39).

    The conceptual law is the (corrected) time-varying point stabilizer of §4.5; the
    derivative of the conceptual law includes its explicit time dependence (erratum 19). With
    `matched` and/or `unmatched`, the robust backstepping of §6.2 (eqs. 6.28-6.64).

    Parameters
    ----------
    c1, c2 : float
        Gains of the stabilizer, ``> 0``.
    epsilon, delta : float
        Linear range and bound of its saturation.
    k : float
        Gain ``k > 0`` on ``l = u - H``.
    mass : array_like, shape (4, 4), optional
        The symmetric positive definite inertia M of the reduced model (default identity).
    initial_inputs : array_like, shape (4,), optional
        Power-form inputs at the start (default at rest).
    matched : Redesign, optional
        Robustness to an uncertainty on the generalized force, ``M u̇ = ū + θ`` (6.45).
    unmatched : Redesign, optional
        Robustness to an uncertainty on the power-form inputs, ``ẏ = g(y)(u + θ)`` (6.29).

    Raises
    ------
    ValueError
        Naming the parameter, for an invalid value (e.g. M not positive definite).

    Examples
    --------
    >>> import auv
    >>> c = auv.controllers.Backstepping(2.0, 2.0, 0.25, 0.5, k=2.0)
    >>> c.model_dict()["kind"]
    'reduced-dynamics'
    """

    _kind = "backstepping"
    _tracking = False

    def __init__(
        self,
        c1: float,
        c2: float,
        epsilon: float,
        delta: float,
        k: float,
        mass: npt.ArrayLike | None = None,
        initial_inputs: npt.ArrayLike | None = None,
        matched: Redesign | None = None,
        unmatched: Redesign | None = None,
    ) -> None:
        self.c1 = float(c1)
        self.c2 = float(c2)
        self.epsilon = float(epsilon)
        self.delta = float(delta)
        self.k = float(k)
        m = np.eye(4) if mass is None else np.asarray(mass, dtype=float)
        if m.shape != (4, 4):
            raise ValueError(f"mass: expected shape (4, 4), got {m.shape}")
        self.mass = m.tolist()
        self.initial_inputs = (
            [0.0] * 4
            if initial_inputs is None
            else floats(np.ravel(initial_inputs), 4, "initial_inputs")
        )
        self.matched = _redesign(matched, "matched")
        self.unmatched = _redesign(unmatched, "unmatched")
        self._model = self.model_dict()
        try:
            self._check()
        except ValueError as e:
            raise ValueError(str(e).replace("model.", "")) from None

    def model_dict(self) -> dict[str, Any]:
        """The ``[model]`` table this controller needs (the reduced dynamics with its M)."""
        return {"kind": "reduced-dynamics", "mass": self.mass}

    def _fields(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "c1": self.c1,
            "c2": self.c2,
            "epsilon": self.epsilon,
            "delta": self.delta,
            "k": self.k,
            "initial_inputs": self.initial_inputs,
        }
        if self.matched is not None:
            out["matched"] = self.matched.to_dict()
        if self.unmatched is not None:
            out["unmatched"] = self.unmatched.to_dict()
        return out
