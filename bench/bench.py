"""`auv` against a hand-written scipy closed loop, side by side in one process (issue #7).

Usage (after ``pip install '.[test]'``, which builds the extension in release mode)::

    python bench/bench.py            # everything, about 3 minutes on 2 cores
    python bench/bench.py --quick    # fewer repetitions and a 2,000-run batch
    python bench/bench.py --only scenarios,integrate --plot growth.png

Prints markdown tables (copied into docs/benchmarks.md):

* ``verify``: the scipy right-hand sides equal the Rust ones (chained state, control and body
  inputs at every recorded sample of `auv.simulate`, and the trajectories);
* ``scenarios``: the book's scenarios A, B, C through ``auv.simulate`` and through
  ``scipy.integrate.solve_ivp(method="RK45")`` on the same equations, tolerances and output
  grid, run alternately; medians, the ratio, nfev of both, the final-state difference; and
  the scipy loop followed by the per-sample outputs a Result holds (x, u, v, references,
  errors) computed in Python;
* ``integrate``: ``auv.integrate`` against ``solve_ivp`` on the same Python callables;
* ``batch``: ``auv.simulate_many`` of perturbed runs on 1 and 2 threads, memory per run and
  RSS across repeated batches (no per-run heap growth);
* ``growth``: time against the simulated horizon and against the tolerance;
* ``transforms``: ``auv.transforms.*`` on 10⁶ states against numpy;
* ``edge``: the latency of one ``auv.simulate`` call of book-4.3 (1001 samples and two end
  points; back to back and after 1 or 20 ms of the caller's own work), to hold against the
  same run in Rust (``cargo bench -p auv-core --bench call_latency``, the same table); then the
  same calls alternating in blocks with the Rust runs (``call_latency -- --serve``, started
  here with cargo), whose difference of medians is the cost of the edge.
"""

from __future__ import annotations

import argparse
import gc
import os
import subprocess
import sys
import time
from pathlib import Path

# OpenBLAS (loaded by numpy/scipy) would otherwise keep threads spinning on the 2 cores that
# the runs below need; neither loop calls BLAS. Set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

import auv  # noqa: E402
import closed_loops as cl  # noqa: E402
from common import (  # noqa: E402
    alternate,
    clock,
    fmt_time,
    load_average,
    machine,
    median,
    rss_bytes,
    spread,
    table,
)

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


# --- verify -----------------------------------------------------------------------------------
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


# --- scenarios --------------------------------------------------------------------------------
def scenarios(loops: list[cl.Loop], reps: int) -> None:
    print("\n## The book's scenarios: auv.simulate vs a scipy loop (rtol 1e-6, atol 1e-9)\n")
    print(
        f"load average before: {load_average()}; CPU pressure {cpu_pressure()}; "
        f"two busy processes each at {pair_speed():.2f}× the speed of one alone (below 1 the "
        f"host shares the two cores, and `auv.simulate`'s two threads slow down); "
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


# --- integrate --------------------------------------------------------------------------------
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


# --- batch ------------------------------------------------------------------------------------
def perturbed(n: int, seed: int = 7) -> list:
    base = auv.Scenario.builtin("book-4.3-approximate-linearization").to_dict()
    x0 = np.array(base["initial"]["chained"])
    rng = np.random.default_rng(seed)
    out = []
    for dx in rng.normal(scale=0.2, size=(n, 6)):
        d = dict(base)
        d["initial"] = {"chained": [float(v) for v in x0 + dx]}
        out.append(auv.Scenario.from_dict(d))
    return out


def batch(n: int, reps: int) -> None:
    print(f"\n## simulate_many: {n} perturbed book-4.3 runs (11 output samples each)\n")
    runs = perturbed(n)
    t_eval = np.linspace(0.0, 10.0, 11)
    auv.simulate_many(runs[:50], threads=2, t_eval=t_eval)  # warm up
    wall: dict[int, list[float]] = {1: [], 2: []}
    cpu: dict[int, list[float]] = {1: [], 2: []}
    nfev = 0
    for _ in range(reps):
        for threads in (1, 2):
            gc.collect()
            c0 = time.process_time()
            dt, results = clock(
                lambda th=threads: auv.simulate_many(runs, threads=th, t_eval=t_eval)
            )
            cpu[threads].append(time.process_time() - c0)
            wall[threads].append(dt)
            nfev = sum(r.stats["nfev"] for r in results if not isinstance(r, BaseException))
            del results
    one, two = median(wall[1]), median(wall[2])
    rows = []
    for threads in (1, 2):
        w, c = median(wall[threads]), median(cpu[threads])
        rows.append(
            [
                threads,
                spread(wall[threads]),
                fmt_time(w / n),
                fmt_time(c / n),
                f"{c / w:.2f}",
                "1.00×" if threads == 1 else f"**{one / two:.2f}×**",
            ]
        )
    print(
        table(
            [
                "threads",
                "wall time per batch (median, min–max)",
                "wall per run",
                "CPU per run",
                "cores used (CPU / wall)",
                "speed-up",
            ],
            rows,
        )
    )
    cores, speed = available_cores(), pair_speed()
    print(
        f"\n{nfev} RHS evaluations per batch ({nfev / n:.0f} per run); load {load_average()}; "
        f"CPU pressure: {cpu_pressure()}; two busy processes obtain {cores:.2f} cores right "
        f"now (the ceiling of the speed-up), each at {speed:.2f}× the speed of one alone (a "
        "probe of 3 s after the batches: below 1 the host shares the two cores, and the "
        "speed-up falls with it)"
    )

    # Memory: RSS before, with the results held, after dropping them; repeated batches.
    gc.collect()
    base_rss = rss_bytes()
    rows = []
    for k in range(3):
        results = auv.simulate_many(runs, threads=2, t_eval=t_eval)
        held = rss_bytes()
        arrays = sum(
            sum(getattr(r, a).nbytes for a in RESULT_ARRAYS)
            for r in results
            if not isinstance(r, BaseException)
        )
        del results
        gc.collect()
        after = rss_bytes()
        rows.append(
            [
                k + 1,
                f"{(held - base_rss) / n / 1024:.1f} KiB",
                f"{arrays / n / 1024:.1f} KiB",
                f"{(after - base_rss) / 2**20:+.1f} MiB",
            ]
        )
    print()
    print(
        table(
            [
                "batch",
                "RSS held per result",
                "of which numpy arrays",
                "RSS after dropping the results, vs before batch 1",
            ],
            rows,
        )
    )


RESULT_ARRAYS = (
    "t", "q", "v", "x", "u", "zeta", "q_ref", "v_ref", "x_ref", "u_ref", "q_error", "x_error",
    "u_error",
)  # fmt: skip


def _burn(seconds: float) -> float:
    """CPU time a busy loop obtains in `seconds` of wall time."""
    start, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        pass
    return time.process_time() - c0


def available_cores(seconds: float = 1.0) -> float:
    """How many cores two busy processes obtain right now (2.0 on an idle 2-core machine)."""
    import multiprocessing

    with multiprocessing.get_context("fork").Pool(2) as pool:
        return sum(pool.map(_burn, [seconds, seconds])) / seconds


def _spin(seconds: float) -> int:
    """Iterations of a busy loop in `seconds` of wall time."""
    start, n = time.perf_counter(), 0
    while time.perf_counter() - start < seconds:
        n += 1
    return n


def pair_speed(seconds: float = 0.2, rounds: int = 5) -> float:
    """How fast each of two busy processes runs, against one alone (1.0 when the two cores are
    independent; lower when the host shares them, as hyperthreads of one core would be).

    The median over `rounds` of one alone, the two together, one alone again: the speed of one
    busy process on this host moves by up to 3× from one second to the next.
    """
    import multiprocessing

    ratios = []
    with multiprocessing.get_context("fork").Pool(2) as pool:
        for _ in range(rounds):
            before = pool.apply(_spin, (seconds,))
            pair = pool.map(_spin, [seconds, seconds])
            after = pool.apply(_spin, (seconds,))
            ratios.append(sum(pair) / (before + after))
    return median(ratios)


def cpu_pressure() -> str:
    """The kernel's CPU pressure (share of time runnable tasks waited for a CPU), if known."""
    try:
        with open("/proc/pressure/cpu") as f:
            some = f.readline().split()
        return f"{some[1]} {some[2]} (% waiting, 10 s / 60 s)"
    except (OSError, IndexError):
        return "unknown"


# --- edge -------------------------------------------------------------------------------------
EDGE_GAPS = (("nothing", 0.0, 1000), ("1 ms busy", 1e-3, 300), ("20 ms busy", 20e-3, 100))


def edge(scale: float) -> None:
    """Latency of one `auv.simulate` call: min, median, p99, calls over 2 ms; and the edge.

    The edge is each call's time less the time of the core run inside it (which the extension
    keeps for ``auv._auv._last_run_seconds()``): measured in one process, call by call, it does
    not depend on how fast the host runs the integration at that minute.
    """
    print("\n## The Python edge: one `auv.simulate` call of book-4.3\n")
    scenario = auv.Scenario.builtin("book-4.3-approximate-linearization")
    rows = []
    for output, t_eval in (("1001 samples", None), ("2 end points", [0.0, 10.0])):
        for between, gap, reps in EDGE_GAPS:
            reps = max(20, int(reps * scale))
            times, runs = [], []
            for _ in range(reps):
                start = time.perf_counter()
                while time.perf_counter() - start < gap:
                    pass
                t0 = time.perf_counter()
                auv.simulate(scenario, t_eval=t_eval)
                times.append(time.perf_counter() - t0)
                runs.append(auv._auv._last_run_seconds())
            edges = sorted(t - r for t, r in zip(times, runs))
            runs.sort()
            times.sort()
            slow = sum(t > 2e-3 for t in times)
            rows.append(
                [
                    output,
                    between,
                    reps,
                    fmt_time(times[0]),
                    fmt_time(times[reps // 2]),
                    fmt_time(times[reps * 99 // 100]),
                    slow,
                    fmt_time(runs[reps // 2]),
                    f"{edges[reps // 2] * 1e6:.1f} µs ({edges[0] * 1e6:.1f} µs)",
                ]
            )
    print(
        table(
            ["`auv.simulate`, output", "between calls", "calls", "min", "median", "p99",
             "over 2 ms", "core run inside, median", "edge: call − run, median (min)"],
            rows,
        )
    )  # fmt: skip


EDGE_AB_GAPS = (("nothing", 0.0, 25), ("1 ms busy", 1e-3, 20), ("20 ms busy", 20e-3, 8))


def edge_interleaved(scale: float) -> None:
    """The calls of `edge`, alternating in blocks with the same run in Rust.

    The Rust runs come from ``cargo bench --bench call_latency -- --serve`` (started here),
    which times blocks of runs on request. Alternating blocks puts both sides on the same
    machine state, which two tables taken one after the other do not: on a host whose speed
    drifts by tens of percent from minute to minute, only this difference is the cost of the
    edge. The first call of each block is not counted on either side (Python's first call after
    the other side's block finds the pool's worker asleep). The busy gap spins on the clock on
    both sides.
    """
    print("\n## The Python edge, interleaved with the same run in Rust (book-4.3)\n")
    root = Path(__file__).resolve().parent.parent
    cmd = ["cargo", "bench", "-q", "-p", "auv-core", "--bench", "call_latency", "--", "--serve"]
    try:
        server = subprocess.Popen(
            cmd, cwd=root, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
        )
    except FileNotFoundError:
        print("cargo is not on PATH: skipped")
        return
    assert server.stdin is not None and server.stdout is not None
    scenario = auv.Scenario.builtin("book-4.3-approximate-linearization")
    two_cores = (os.cpu_count() or 1) >= 2
    outputs = (("1001 samples", None, "all"), ("2 end points", [0.0, 10.0], "ends"))
    rows = []
    for output, t_eval, which in outputs:
        for between, gap, per in EDGE_AB_GAPS:
            # What auv.simulate chooses (simulate.rs: parallel_samples_pay): parallel samples
            # for 1001 points on two cores (1000 points or more always; 64 or more when the
            # previous call ended under 1 ms ago), the two end points on one thread.
            parallel = two_cores and which == "all"
            rust: list[float] = []
            python: list[float] = []
            for _ in range(max(4, int(12 * scale))):
                server.stdin.write(f"{per + 1} {gap} {int(parallel)} {which}\n")
                server.stdin.flush()
                reply = server.stdout.readline().split()
                if not reply:
                    print(f"`{' '.join(cmd)}` ended early: skipped")
                    return
                rust += [float(x) for x in reply[1:]]
                for i in range(per + 1):
                    start = time.perf_counter()
                    while time.perf_counter() - start < gap:
                        pass
                    t0 = time.perf_counter()
                    auv.simulate(scenario, t_eval=t_eval)
                    if i:
                        python.append(time.perf_counter() - t0)
            r, p = median(rust), median(python)
            rows.append(
                [
                    output,
                    between,
                    "parallel samples" if parallel else "one thread",
                    len(python),
                    f"{fmt_time(r)} ({fmt_time(min(rust))})",
                    f"{fmt_time(p)} ({fmt_time(min(python))})",
                    f"{(p - r) * 1e6:+.0f} µs",
                ]
            )
    server.stdin.close()
    server.wait()
    print(
        table(
            ["output", "between calls", "run", "calls per side", "Rust median (min)",
             "`auv.simulate` median (min)", "difference of medians"],
            rows,
        )
    )  # fmt: skip


# --- growth -----------------------------------------------------------------------------------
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


# --- transforms -------------------------------------------------------------------------------
def numpy_to_chained(q: np.ndarray) -> np.ndarray:
    """The chained form (3.23) vectorized in numpy: the best a numpy user can do."""
    th, psi = q[:, 4], q[:, 5]
    beta = -np.arctan(np.tan(0.5 * psi) * np.tan(0.5 * th))
    return np.stack(
        [
            q[:, 0],
            np.tan(psi),
            q[:, 1],
            -np.tan(th) / np.cos(psi),
            q[:, 2],
            np.tan(0.5 * q[:, 3] + beta),
        ],
        axis=1,
    )


def transforms(n: int, reps: int) -> None:
    print(f"\n## auv.transforms on N = {n:.0e} states (C-contiguous float64)\n")
    rng = np.random.default_rng(3)
    q = np.column_stack([rng.normal(size=(n, 3)), rng.uniform(-1.2, 1.2, size=(n, 3))])
    x = auv.transforms.to_chained(q)
    v = rng.normal(size=(n, 4))
    u = auv.transforms.chained_inputs(q, v)
    p = auv.transforms.to_power(x)
    out = np.empty_like(q)
    cases = {
        "to_chained": lambda: auv.transforms.to_chained(q),
        "from_chained": lambda: auv.transforms.from_chained(x),
        "chained_inputs": lambda: auv.transforms.chained_inputs(q, v),
        "body_inputs": lambda: auv.transforms.body_inputs(q, u),
        "to_power": lambda: auv.transforms.to_power(x),
        "from_power": lambda: auv.transforms.from_power(p),
        "to_chained, out= (reused)": lambda: auv.transforms.to_chained(q, out=out),
        "from_chained, out= (reused)": lambda: auv.transforms.from_chained(x, out=out),
        "numpy: q.copy() (memory floor)": lambda: q.copy(),
        "numpy: np.copyto(out, q) (floor with out=)": lambda: np.copyto(out, q),
        "numpy: to_chained vectorized": lambda: numpy_to_chained(q),
    }
    times = alternate(cases, reps)
    assert np.allclose(numpy_to_chained(q), x, rtol=0, atol=1e-9)
    # Each call against the copy of the same round: the host's phase moves both together.
    copy = times["numpy: q.copy() (memory floor)"]
    rows = [
        [
            name,
            spread(ts),
            f"{median(ts) / n * 1e9:.1f} ns",
            f"{median([t / c for t, c in zip(ts, copy, strict=True)]):.2f}×",
        ]
        for name, ts in times.items()
    ]
    print(
        table(
            ["call", "time (median, min–max)", "per state", "against the copy (per round, median)"],
            rows,
        )
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions, smaller batch")
    ap.add_argument("--reps", type=int, default=None, help="alternating rounds per figure")
    ap.add_argument("--batch", type=int, default=None, help="runs in the simulate_many batch")
    ap.add_argument(
        "--only",
        default="verify,scenarios,integrate,batch,growth,transforms",
        help="comma-separated sections (edge: not in the default, scripts/bench.sh runs it "
        "right after its Rust counterpart)",
    )
    ap.add_argument("--plot", default=None, help="write the cost-growth plot (PNG) here")
    args = ap.parse_args()
    reps = args.reps or (5 if args.quick else 11)
    n_batch = args.batch or (2000 if args.quick else 10_000)
    only = set(args.only.split(","))

    print("# auv benchmarks (bench/bench.py)\n")
    print(table(["", ""], machine()))
    loops = cl.loops()
    if "verify" in only and not verify(loops):
        sys.exit(1)
    if "scenarios" in only:
        scenarios(loops, reps)
    if "integrate" in only:
        integrate(loops, max(3, reps // 2))
    if "batch" in only:
        batch(n_batch, 2 if args.quick else 3)
    if "growth" in only:
        growth(loops, reps, args.plot)
    if "transforms" in only:
        transforms(10**6, max(3, reps // 2))
    if "edge" in only:
        edge(0.3 if args.quick else 1.0)
        edge_interleaved(0.3 if args.quick else 1.0)
    print(f"\nload average at the end: {load_average()}")


if __name__ == "__main__":
    main()
