"""``auv.simulate_many`` over a batch of perturbed runs: wall and CPU time on 1 and 2 threads,
and the memory a batch holds and gives back."""

from __future__ import annotations

import gc
import time

import auv
import numpy as np
from common import clock, fmt_time, load_average, median, rss_bytes, spread, table
from host import available_cores, cpu_pressure, pair_speed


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


def monte_carlo(n: int, reps: int) -> None:
    """``auv.monte_carlo`` of book-4.3: runs per second on 1 and 2 threads, and the memory a
    study holds (its metrics, no trajectories)."""
    print(f"\n## monte_carlo: {n} runs of book-4.3 (the 1001-sample grid; metrics kept)\n")
    scenario = auv.Scenario.builtin("book-4.3-approximate-linearization")
    spread_q0 = [0.1] * 3 + [0.05] * 3

    def study(threads: int):
        return auv.monte_carlo(scenario, runs=n, threads=threads, initial_spread=spread_q0)

    study(2)  # warm up
    wall: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(reps):
        for threads in (1, 2):
            gc.collect()
            wall[threads].append(clock(lambda th=threads: study(th))[0])
    held = study(2)
    metrics = ("q0", "final_error", "max_error", "integral_squared_error", "control_effort",
               "t_end", "nfev", "failed")  # fmt: skip
    held_bytes = sum(getattr(held, m).nbytes for m in metrics)
    failures = int(held.failed.sum())
    del held
    one = median(wall[1])
    rows = [
        [
            threads,
            spread(wall[threads]),
            f"{n / median(wall[threads]):,.0f}",
            "1.00×" if threads == 1 else f"**{one / median(wall[threads]):.2f}×**",
        ]
        for threads in (1, 2)
    ]
    print(table(["threads", "wall time per study", "runs per second", "speed-up"], rows))
    print(
        f"\nA study of {n} runs keeps its metrics, {held_bytes / 2**10:.0f} KiB as arrays "
        f"({held_bytes / n:.0f} B a run, no trajectories); {failures} failed runs; "
        f"load {load_average()}"
    )
