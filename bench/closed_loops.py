"""The book's three closed loops written by hand for scipy, as a user would without `auv`.

Each right-hand side is the same nonlinear system that `auv.simulate` integrates
(crates/auv-core/src/simulate.rs): the state is ``s = [q; ζ]`` with the vehicle configuration
``q = [x, y, z, φ, θ, ψ]`` and the controller's compensator ``ζ``; at every evaluation

1. the chained coordinates ``x = T(q)`` (eq. 3.23, closed form of
   crates/auv-core/src/transforms/chained_form.rs),
2. the reference from the flat outputs of the sinusoid (eqs. 4.2-4.3, 4.7;
   crates/auv-core/src/reference/),
3. the control law in chained coordinates (crates/auv-core/src/controllers/),
4. the body inputs ``v = F(q)⁻¹ u`` (inverse of the corrected eq. 3.25,
   crates/auv-core/src/transforms/chained_input.rs),
5. the kinematics ``q̇ = G(q) v`` (eq. 3.13, crates/auv-core/src/models/auv_kinematic.rs).

Scalars go through :mod:`math` (faster than numpy ufuncs on scalars); the RHS returns a numpy
array, as ``solve_ivp`` expects. The singularity events of the Rust loop are left out: they
never fire on these runs, and leaving them out only makes the scipy loop faster.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

# The book's sinusoid (eq. 4.7): x = t, y = a sin ωt, z = 1, x6 = 0.
AMPLITUDE = 1.0
OMEGA = math.pi
SPEED = 1.0
ORIGIN = (0.0, 0.0, 1.0)


def chained(q):
    """``x = T(q)`` (eq. 3.23): ``x6 = tan(φ/2 + β)``, ``β = −atan(tan(ψ/2) tan(θ/2))``."""
    th, psi = q[4], q[5]
    beta = -math.atan(math.tan(0.5 * psi) * math.tan(0.5 * th))
    return (
        q[0],
        math.tan(psi),
        q[1],
        -math.tan(th) / math.cos(psi),
        q[2],
        math.tan(0.5 * q[3] + beta),
    )


def from_chained(x):
    """``q = T⁻¹(x)``: ``ψ = atan x2``, ``θ = atan(−x4 cos ψ)``, φ from x6 and β."""
    psi = math.atan(x[1])
    th = math.atan(-x[3] * math.cos(psi))
    minus_beta = math.atan(math.tan(0.5 * psi) * math.tan(0.5 * th))
    phi = 2.0 * (math.atan(x[5]) + minus_beta)
    phi = math.remainder(phi, 2.0 * math.pi)
    return np.array([x[0], x[2], x[4], phi, th, psi])


def body_inputs(q, u):
    """``v = F(q)⁻¹ u`` (inverse of the corrected eq. 3.25), in the order ψ̇, θ̇, then rates."""
    phi, th, psi = q[3], q[4], q[5]
    sphi, cphi = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(th), math.cos(th)
    spsi, cpsi = math.sin(psi), math.cos(psi)
    a, b = math.tan(0.5 * psi), math.tan(0.5 * th)
    w = 1.0 + a * a * b * b
    x6 = math.tan(0.5 * phi - math.atan(a * b))
    k = 1.0 + x6 * x6
    p_psi = 0.5 * (1.0 + a * a) * b / w
    p_th = 0.5 * a * (1.0 + b * b) / w
    vx = u[0] / (cpsi * cth)
    psi_dot = cpsi * cpsi * u[1]
    th_dot = -cth * cth * cpsi * u[2] - cth * sth * spsi * cpsi * u[1]
    wy = cphi * th_dot + sphi * cth * psi_dot
    wz = -sphi * th_dot + cphi * cth * psi_dot
    phi_dot = 2.0 * (u[3] / k + p_psi * psi_dot + p_th * th_dot)
    wx = phi_dot - sth * psi_dot
    return vx, wx, wy, wz


def kinematics(q, v):
    """``q̇ = G(q) v`` (eq. 3.13)."""
    sphi, cphi = math.sin(q[3]), math.cos(q[3])
    sth, cth = math.sin(q[4]), math.cos(q[4])
    spsi, cpsi = math.sin(q[5]), math.cos(q[5])
    tth = sth / cth
    vx, wx, wy, wz = v
    return (
        cth * cpsi * vx,
        cth * spsi * vx,
        -sth * vx,
        wx + sphi * tth * wy + cphi * tth * wz,
        cphi * wy - sphi * wz,
        sphi / cth * wy + cphi / cth * wz,
    )


def flat_outputs(t):
    """The sinusoid's flat outputs ``(x, y, z, x6)`` and their first two derivatives."""
    s, c = math.sin(OMEGA * t), math.cos(OMEGA * t)
    a, w = AMPLITUDE, OMEGA
    value = (ORIGIN[0] + SPEED * t, ORIGIN[1] + a * s, ORIGIN[2], 0.0)
    rate = (SPEED, a * w * c, 0.0, 0.0)
    accel = (0.0, -a * w * w * s, 0.0, 0.0)
    return value, rate, accel


def chained_reference(t):
    """``(x_d, u_d)`` of eqs. (4.2)-(4.3) from the flat outputs."""
    p, d, dd = flat_outputs(t)
    xdot = d[0]
    x_d = (p[0], d[1] / xdot, p[1], d[2] / xdot, p[2], p[3])
    xdot2 = xdot * xdot
    u_d = (
        xdot,
        (xdot * dd[1] - d[1] * dd[0]) / xdot2,
        (xdot * dd[2] - d[2] * dd[0]) / xdot2,
        d[3],
    )
    return x_d, u_d


# --- A: approximate linearization (§4.3, eqs. 4.16-4.17), all poles at −2 --------------------
K_APPROX = (2.0, 4.0, 4.0, 4.0, 4.0, 2.0)


def control_approx(t, x):
    """Chained inputs of the approximate-linearization law (4.17)."""
    x_d, u_d = chained_reference(t)
    k = K_APPROX
    ud1 = u_d[0]
    e = [x[i] - x_d[i] for i in range(6)]
    return (
        u_d[0] - k[0] * e[0],
        u_d[1] - k[1] * e[1] - k[2] / ud1 * e[2],
        u_d[2] - k[3] * e[3] - k[4] / ud1 * e[4],
        u_d[3] - k[5] * e[5],
    )


def rhs_approx(t, s):
    """Book 4.3: ``q̇ = G(q) F(q)⁻¹ u(t, T(q))``."""
    u = control_approx(t, chained(s))
    return np.array(kinematics(s, body_inputs(s, u)))


# --- B: dynamic feedback linearization (§4.4, eqs. 4.24-4.30), kv = kp = 4 -------------------
KV = (4.0, 4.0, 4.0, 4.0)
KP = (4.0, 4.0, 4.0, 4.0)


def control_dynamic(t, x, zeta):
    """Chained inputs and compensator rates of dynamic feedback linearization (4.24-4.30)."""
    value, rate, accel = flat_outputs(t)
    z1, z4 = zeta[0], zeta[1]
    z = (x[0], x[2], x[4], x[5])
    zdot = (z1, x[1] * z1, x[3] * z1, z4)
    r = [accel[i] + KV[i] * (rate[i] - zdot[i]) + KP[i] * (value[i] - z[i]) for i in range(4)]
    u = (z1, (r[1] - x[1] * r[0]) / z1, (r[2] - x[3] * r[0]) / z1, z4)
    return u, (r[0], r[3])


def rhs_dynamic(t, s):
    """Book 4.4: ``[q̇; ζ̇]`` with the compensator ``ζ = (ζ1, ζ2)``."""
    u, zeta_dot = control_dynamic(t, chained(s), (s[6], s[7]))
    qdot = kinematics(s, body_inputs(s, u))
    return np.array(qdot + zeta_dot)


# --- C: time-varying point stabilization (§4.5, eq. 4.40 with the corrected sign) ------------
C1, C2, EPSILON, DELTA = 2.0, 2.0, 0.25, 0.5


def saturation(z):
    """σ: identity on [−ε, ε], ``sign(z)(ε + (δ − ε) h((|z| − ε)/(δ − ε)))`` outside."""
    if abs(z) <= EPSILON:
        return z
    sign = math.copysign(1.0, z)
    w = DELTA - EPSILON
    s = (abs(z) - EPSILON) / w
    s2 = s * s
    return (s / math.sqrt(math.sqrt(s2 * s2 + 1.0)) * w + EPSILON) * sign


def control_time_varying(t, x):
    """Power-form law (4.40), corrected: ``u2 = −y2 − c1 σ(z1) cos t`` etc."""
    y1, y2, y3, y4 = x[0], x[1], x[3], x[5]
    z1, z2 = x[0] * x[1] - x[2], x[0] * x[3] - x[4]
    s, c = math.sin(t), math.cos(t)
    rho = z1 * z1 + z2 * z2 + y4 * y4
    return (
        -y1 + saturation(rho) * (c - s),
        -y2 + saturation(z1) * c * (-C1),
        -y3 + saturation(z2) * c * (-C2),
        -y4,
    )


def rhs_time_varying(t, s):
    """Book 4.5: ``q̇ = G(q) F(q)⁻¹ H(p(T(q)), t)``."""
    u = control_time_varying(t, chained(s))
    return np.array(kinematics(s, body_inputs(s, u)))


@dataclass(frozen=True)
class Loop:
    """One book scenario: its name in `auv`, the scipy RHS and the initial state."""

    name: str
    short: str
    rhs: Callable
    y0: np.ndarray
    t_end: float
    step: float

    @property
    def t_eval(self) -> np.ndarray:
        n = round(self.t_end / self.step)
        return np.linspace(0.0, self.t_end, n + 1)


def loops() -> list[Loop]:
    """The three book scenarios of examples/scenarios/ (their [initial] states)."""
    q_a = from_chained((1.0, math.pi, 2.0, 0.0, 3.0, 0.0))
    q_b = from_chained((1.0, 1.0, 2.0, 0.0, -3.0, -2.0))
    _, rate, _ = flat_outputs(0.0)
    zeta_b = np.array([rate[0], rate[3]])  # ζ(0) = (ż_d1(0), ż_d4(0)), eq. (4.32)
    # The power-form start [y1..y4, z1, z2] = [-5, -2, -7, -5, 0.5, 0.1] (eq. 4.37).
    q_c = from_chained((-5.0, -2.0, 10.0 - 0.5, -7.0, 35.0 - 0.1, -5.0))
    return [
        Loop("book-4.3-approximate-linearization", "A", rhs_approx, q_a, 10.0, 0.01),
        Loop(
            "book-4.4-dynamic-feedback", "B", rhs_dynamic, np.concatenate([q_b, zeta_b]), 10.0, 0.01
        ),
        Loop("book-4.5-point-stabilization", "C", rhs_time_varying, q_c, 120.0, 0.05),
    ]


def controls_at(loop: Loop, t: float, s) -> tuple[tuple, tuple, tuple]:
    """``(x, u, v)`` of the scipy loop at ``(t, s)``: to compare with the samples of `auv`."""
    x = chained(s)
    if loop.short == "A":
        u = control_approx(t, x)
    elif loop.short == "B":
        u, _ = control_dynamic(t, x, (s[6], s[7]))
    else:
        u = control_time_varying(t, x)
    return x, u, body_inputs(s, u)


def outputs(loop: Loop, sol) -> dict[str, np.ndarray]:
    """What ``auv.simulate`` returns beside the states, from a ``solve_ivp`` solution.

    A user of the scipy loop who wants the book's figures computes these at every output
    sample: the chained state and inputs, the body inputs, and (when tracking) the reference
    ``x_d``, ``u_d``, ``q_d = T⁻¹(x_d)``, ``v_d = F(q_d)⁻¹u_d`` and the errors. Written the
    straightforward way, one sample at a time with the same functions as the RHS.
    """
    n = sol.t.size
    cols = {k: np.empty((n, m)) for k, m in (("x", 6), ("u", 4), ("v", 4))}
    tracking = loop.short != "C"
    if tracking:
        for k, m in (("x_ref", 6), ("u_ref", 4), ("q_ref", 6), ("v_ref", 4)):
            cols[k] = np.empty((n, m))
    y = sol.y.T
    for i in range(n):
        t, s = float(sol.t[i]), y[i]
        x, u, v = controls_at(loop, t, s)
        cols["x"][i], cols["u"][i], cols["v"][i] = x, u, v
        if tracking:
            x_d, u_d = chained_reference(t)
            q_d = from_chained(x_d)
            cols["x_ref"][i], cols["u_ref"][i] = x_d, u_d
            cols["q_ref"][i], cols["v_ref"][i] = q_d, body_inputs(q_d, u_d)
    if tracking:
        q_error = y[:, :6] - cols["q_ref"]
        q_error[:, 3:] = np.remainder(q_error[:, 3:] + math.pi, 2.0 * math.pi) - math.pi
        cols["q_error"] = q_error
        cols["x_error"] = cols["x"] - cols["x_ref"]
        cols["u_error"] = cols["u"] - cols["u_ref"]
    return cols
