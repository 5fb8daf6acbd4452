"""auv against a hand-written scipy closed loop on the same equations: the verification that
the two compute the same, the book's scenarios side by side, ``auv.integrate`` against
``solve_ivp`` on the same Python callable, and the cost growth with horizon and tolerance."""

from __future__ import annotations

import auv
import closed_loops as cl
import numpy as np
from common import alternate, clock, fmt_time, load_average, median, spread, table
from host import cpu_pressure, pair_speed
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-6, 1e-9


def scipy_run(loop: cl.Loop, rtol=RTOL, atol=ATOL, t_end=None, t_eval=None):
    t_end = loop.t_end if t_end is None else t_end
    t_eval = loop.t_eval if t_eval is None else t_eval
    return solve_ivp(
        loop.rhs, (0.0, t_end), loop.y0, method="RK45", rtol=rtol, atol=atol, t_eval=t_eval
    )


def auv_run(scenario, rtol=RTOL, atol=ATOL, t_eval=None):
    return auv.simulate(scenario, rtol=rtol, atol=atol, t_eval=t_eval)


def final_state(result) -> np.ndarray:
    return np.concatenate([result.q[-1], result.zeta[-1]])


def verify(loops: list[cl.Loop]) -> bool:
    """The scipy RHS pieces equal the Rust ones at every sample; the trajectories agree."""
    print("\n## Verification: the scipy loops are the Rust loops\n")
    rows, ok = [], True
    for loop in loops:
        r = auv_run(auv.Scenario.builtin(loop.name))
        dx = du = dv = 0.0
        for i in range(len(r.t)):
            s = np.concatenate([r.q[i], r.zeta[i]])
            x, u, v = cl.controls_at(loop, float(r.t[i]), s)
            dx = max(dx, float(np.max(np.abs(np.subtract(x, r.x[i])))))
            du = max(du, float(np.max(np.abs(np.subtract(u, r.u[i])))))
            dv = max(dv, float(np.max(np.abs(np.subtract(v, r.v[i])))))
        sol = scipy_run(loop)
        dq = float(np.max(np.abs(sol.y[:6].T - r.q)))
        rows.append([loop.short, len(r.t), f"{dx:.1e}", f"{du:.1e}", f"{dv:.1e}", f"{dq:.1e}"])
        ok &= max(dx, du, dv) < 1e-9 and dq < 1e-5
    print(
        table(
            [
                "scenario",
                "samples",
                "max |Δx| (T(q))",
                "max |Δu| (control law)",
                "max |Δv| (F(q)⁻¹u)",
                "max |Δq| over the run",
            ],
            rows,
        )
    )
    print(f"\nverification {'passed' if ok else 'FAILED'}")
    return ok


def scenarios(loops: list[cl.Loop], reps: int) -> None:
    print("\n## The book's scenarios: auv.simulate vs a scipy loop (rtol 1e-6, atol 1e-9)\n")
    print(
        f"load average before: {load_average()}; CPU pressure {cpu_pressure()}; "
        f"two busy processes each at {pair_speed():.2f}× the speed of one alone (below 1 the "
        f"host shares the two cores); "
        f"{reps} alternating rounds\n"
    )
    rows = []
    for loop in loops:
        scenario = auv.Scenario.builtin(loop.name)
        sol = scipy_run(loop)
        r = auv_run(scenario)
        t_scipy = clock(lambda loop=loop: scipy_run(loop))[0]
        t_auv = clock(lambda s=scenario: auv_run(s))[0]
        inner = max(1, round(t_scipy / max(t_auv, 1e-6) / 4))

        def scipy_outputs(loop=loop):
            return cl.outputs(loop, scipy_run(loop))

        times = alternate(
            {
                "scipy": lambda loop=loop: scipy_run(loop),
                "scipy+outputs": scipy_outputs,
                "auv": lambda s=scenario: auv_run(s),
            },
            reps,
            inner={"auv": min(inner, 50)},
        )
        ratio = median(times["scipy"]) / median(times["auv"])
        best = min(times["scipy"]) / min(times["auv"])
        ratio_out = median(times["scipy+outputs"]) / median(times["auv"])
        nfev_a, nfev_s = r.stats["nfev"], sol.nfev
        diff = np.abs(final_state(r) - sol.y[:, -1])
        tol = RTOL * np.abs(sol.y[:, -1]) + ATOL
        # The outputs of the scipy user's loop are the Result's (to the integration
        # tolerance: the states differ by rounding only, see the verification).
        out = scipy_outputs()
        dout = max(float(np.max(np.abs(out[k] - getattr(r, k)))) for k in out)
        rows.append(
            [
                f"{loop.short} {loop.name}",
                f"{loop.t_end:g} s, {len(loop.t_eval)}",
                spread(times["scipy"]),
                spread(times["auv"]),
                f"**{ratio:.0f}×** / {best:.0f}×",
                f"{nfev_s} / {nfev_a} ({100 * (nfev_a - nfev_s) / nfev_s:+.1f} %)",
                f"{diff.max():.1e} ({'≤' if np.all(diff <= tol) else '>'} rtol·|y|+atol)",
                spread(times["scipy+outputs"]),
                f"**{ratio_out:.0f}×** (outputs max |Δ| {dout:.0e})",
            ]
        )
    print(
        table(
            [
                "scenario",
                "horizon, samples",
                "scipy solve_ivp RK45",
                "auv.simulate",
                "ratio of medians / of minima",
                "nfev scipy / auv",
                "final state max |Δ|",
                "scipy + the Result's outputs",
                "ratio with outputs",
            ],
            rows,
        )
    )
    print(f"\nload average after: {load_average()}")


def integrate(loops: list[cl.Loop], reps: int) -> None:
    print("\n## auv.integrate vs scipy solve_ivp on the same Python callable\n")
    decay_rates = np.linspace(0.5, 5.0, 10)

    def decay(t, y):
        return -decay_rates * y

    problems = [
        ("book-4.3 closed loop (scalar math RHS)", loops[0].rhs, loops[0].y0, 10.0, 1e-6, 1e-9),
        ("10-dim linear decay (one numpy op)", decay, np.ones(10), 10.0, 1e-8, 1e-10),
    ]
    rows = []
    for name, fun, y0, t_end, rtol, atol in problems:
        ours = auv.integrate(fun, (0.0, t_end), y0, rtol=rtol, atol=atol)
        theirs = solve_ivp(fun, (0.0, t_end), y0, method="RK45", rtol=rtol, atol=atol)
        n_calls = ours.nfev

        def call_only(fun=fun, y0=y0, n=n_calls):
            for _ in range(n):
                fun(0.5, y0)

        times = alternate(
            {
                "scipy": lambda f=fun, y=y0, te=t_end, r=rtol, a=atol: solve_ivp(
                    f, (0.0, te), y, method="RK45", rtol=r, atol=a
                ),
                "auv": lambda f=fun, y=y0, te=t_end, r=rtol, a=atol: auv.integrate(
                    f, (0.0, te), y, rtol=r, atol=a
                ),
                "calls": call_only,
            },
            reps,
        )
        t_s, t_a, t_c = (median(times[k]) for k in ("scipy", "auv", "calls"))
        rows.append(
            [
                name,
                f"{theirs.nfev} / {ours.nfev}",
                spread(times["scipy"]),
                spread(times["auv"]),
                f"**{t_s / t_a:.1f}×**",
                fmt_time(t_c),
                f"{fmt_time((t_s - t_c) / theirs.nfev)} / {fmt_time((t_a - t_c) / ours.nfev)}",
            ]
        )
    print(
        table(
            [
                "problem",
                "nfev scipy / auv",
                "scipy",
                "auv.integrate",
                "ratio",
                "the nfev calls alone (Python)",
                "overhead per evaluation scipy / auv",
            ],
            rows,
        )
    )


def growth(loops: list[cl.Loop], reps: int, plot: str | None) -> None:
    loop = loops[0]
    base = auv.Scenario.builtin(loop.name).to_dict()
    print("\n## Cost growth, book-4.3 (auv.simulate vs scipy, output every 0.01 s)\n")
    rows, horizon_pts = [], []
    for t_end in (5.0, 10.0, 20.0, 40.0, 80.0):
        d = dict(base)
        d["time"] = dict(base["time"], end=t_end)
        scenario = auv.Scenario.from_dict(d)
        t_eval = np.linspace(0.0, t_end, round(t_end / 0.01) + 1)
        r = auv_run(scenario)
        sol = scipy_run(loop, t_end=t_end, t_eval=t_eval)
        times = alternate(
            {
                "scipy": lambda te=t_end, tv=t_eval: scipy_run(loop, t_end=te, t_eval=tv),
                "auv": lambda s=scenario: auv_run(s),
            },
            max(2, reps // 2),
            inner={"auv": 5},
        )
        ts, ta = median(times["scipy"]), median(times["auv"])
        horizon_pts.append((t_end, ts, ta))
        rows.append(
            [
                f"{t_end:g} s",
                f"{sol.nfev} / {r.stats['nfev']}",
                fmt_time(ts),
                fmt_time(ta),
                f"{ts / ta:.0f}×",
            ]
        )
    print(table(["horizon", "nfev scipy / auv", "scipy", "auv", "ratio"], rows))

    print("\n### Against the tolerance (10 s, atol = rtol·1e-3)\n")
    rows, tol_pts = [], []
    scenario = auv.Scenario.builtin(loop.name)
    for rtol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        atol = rtol * 1e-3
        r = auv_run(scenario, rtol=rtol, atol=atol)
        sol = scipy_run(loop, rtol=rtol, atol=atol)
        times = alternate(
            {
                "scipy": lambda r_=rtol, a_=atol: scipy_run(loop, rtol=r_, atol=a_),
                "auv": lambda r_=rtol, a_=atol: auv_run(scenario, rtol=r_, atol=a_),
            },
            max(2, reps // 2),
            inner={"auv": 5},
        )
        ts, ta = median(times["scipy"]), median(times["auv"])
        tol_pts.append((rtol, ts, ta, r.stats["nfev"]))
        err = float(np.max(np.abs(final_state(r) - sol.y[:, -1])))
        rows.append(
            [
                f"{rtol:.0e}",
                f"{sol.nfev} / {r.stats['nfev']}",
                fmt_time(ts),
                fmt_time(ta),
                f"{ts / ta:.0f}×",
                f"{err:.1e}",
            ]
        )
    print(
        table(
            ["rtol", "nfev scipy / auv", "scipy", "auv", "ratio", "final max |Δ| auv − scipy"],
            rows,
        )
    )
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
        h = np.array(horizon_pts)
        a.loglog(h[:, 0], h[:, 1], "o-", label="scipy solve_ivp RK45")
        a.loglog(h[:, 0], h[:, 2], "s-", label="auv.simulate")
        a.set_xlabel("simulated horizon (s)")
        a.set_ylabel("wall time (s)")
        a.legend()
        a.grid(True, which="both", alpha=0.3)
        p = np.array(tol_pts)
        b.loglog(p[:, 0], p[:, 1], "o-", label="scipy solve_ivp RK45")
        b.loglog(p[:, 0], p[:, 2], "s-", label="auv.simulate")
        b.invert_xaxis()
        b.set_xlabel("rtol (atol = rtol·1e-3)")
        b.legend()
        b.grid(True, which="both", alpha=0.3)
        fig.suptitle("book-4.3 closed loop, 10 s (right) / 0.01 s output grid")
        fig.tight_layout()
        fig.savefig(plot, dpi=100)
        print(f"\nplot written to {plot}")
