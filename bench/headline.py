"""The headline: `auv.simulate` of the book's §4.3.1 closed loop against the same loop written
around `scipy.integrate.solve_ivp(method="RK45")`, cold and warm, alternating in one process.

Each round runs the scipy loop, then one `auv.simulate` call (cold: the caches and the allocator
as the scipy run left them, as in a user's script), then reads every column the Result derives
from the states when first read (`v`, `x`, `u`, the references and errors, which the scipy loop
does not compute), then a loop of calls (warm: their median).
The ratio is taken round by round, scipy's time over the cold call's, so that both sides see the
same minute of the machine. Every round asserts that the two took the same steps (nfev) and
ended in the same state (within the tolerance).

With ``--load K``, the cold and warm calls are also measured with K busy processes competing
for the cores, against the quiet ones.

Usage (after ``pip install '.[test]'``)::

    python bench/headline.py                # 15 rounds, the table
    python bench/headline.py --load 2       # and under two busy processes
    python bench/headline.py --quick        # 2 rounds, the assertions only (CI)
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy: no spinning BLAS threads

sys.path.insert(0, str(Path(__file__).resolve().parent))

import auv  # noqa: E402
import closed_loops as cl  # noqa: E402
import numpy as np  # noqa: E402
from common import fmt_time, machine, median, table  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

RTOL, ATOL = 1e-6, 1e-9
WARM_CALLS = 20
DERIVED = ("v", "x", "u", "q_ref", "v_ref", "x_ref", "u_ref", "q_error", "x_error", "u_error")


def scipy_loop(loop: cl.Loop):
    return solve_ivp(
        loop.rhs, (0.0, loop.t_end), loop.y0, method="RK45", rtol=RTOL, atol=ATOL,
        t_eval=loop.t_eval,
    )  # fmt: skip


def timed(fun):
    start = time.perf_counter()
    value = fun()
    return time.perf_counter() - start, value


def check(sol, result) -> None:
    """The two runs took the same steps and ended in the same state."""
    assert sol.nfev == result.stats["nfev"], (sol.nfev, result.stats)
    final = np.concatenate([result.q[-1], result.zeta[-1]])
    diff = np.abs(final - sol.y[:, -1])
    assert np.all(diff <= RTOL * np.abs(sol.y[:, -1]) + ATOL), diff.max()


def rounds(loop: cl.Loop, scenario, n: int) -> dict[str, list[float]]:
    """Per round: the scipy loop, one cold call, the median of a warm loop."""
    out: dict[str, list[float]] = {"scipy": [], "cold": [], "columns": [], "warm": [], "nfev": []}
    for _ in range(n):
        t_scipy, sol = timed(lambda: scipy_loop(loop))
        t_cold, result = timed(lambda: auv.simulate(scenario, rtol=RTOL, atol=ATOL))
        t_columns, _ = timed(lambda: [getattr(result, k) for k in DERIVED])  # noqa: B023
        check(sol, result)
        warm = [timed(lambda: auv.simulate(scenario, rtol=RTOL, atol=ATOL))[0]]
        warm += [timed(lambda: auv.simulate(scenario, rtol=RTOL, atol=ATOL))[0]
                 for _ in range(WARM_CALLS - 1)]  # fmt: skip
        out["scipy"].append(t_scipy)
        out["cold"].append(t_cold)
        out["columns"].append(t_columns)
        out["warm"].append(median(warm))
        out["nfev"].append(sol.nfev)
    return out


def spin() -> None:
    while True:
        pass


def row(label: str, t: dict[str, list[float]]) -> list[object]:
    cold_ratio = [s / c for s, c in zip(t["scipy"], t["cold"], strict=True)]
    warm_ratio = [s / w for s, w in zip(t["scipy"], t["warm"], strict=True)]
    every = [c + d for c, d in zip(t["cold"], t["columns"], strict=True)]
    every_ratio = [s / e for s, e in zip(t["scipy"], every, strict=True)]
    return [
        label,
        fmt_time(median(t["scipy"])),
        f"{fmt_time(median(t['cold']))} ({fmt_time(min(t['cold']))}–{fmt_time(max(t['cold']))})",
        fmt_time(median(t["warm"])),
        f"**{median(cold_ratio):.0f}×** ({min(cold_ratio):.0f}–{max(cold_ratio):.0f}×)",
        f"{median(warm_ratio):.0f}×",
        f"{median(t['cold']) / median(t['warm']):.2f}",
        fmt_time(median(t["columns"])),
        f"{median(every_ratio):.0f}×",
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--load", type=int, default=0, help="busy processes for a second table")
    ap.add_argument("--quick", action="store_true", help="2 rounds, the assertions only")
    args = ap.parse_args()
    loop = cl.loops()[0]
    scenario = auv.Scenario.builtin(loop.name)
    if args.quick:
        rounds(loop, scenario, 2)
        print("headline: nfev and final states agree (book-4.3, auv.simulate against solve_ivp)")
        return
    print("# The headline: book-4.3 through auv.simulate against a scipy loop\n")
    print(table(["", ""], machine()))
    print()
    quiet = rounds(loop, scenario, args.rounds)
    rows = [row("quiet", quiet)]
    if args.load:
        spinners = [multiprocessing.Process(target=spin, daemon=True) for _ in range(args.load)]
        for s in spinners:
            s.start()
        try:
            busy = rounds(loop, scenario, args.rounds)
        finally:
            for s in spinners:
                s.terminate()
        rows.append(row(f"{args.load} busy processes", busy))
    print(
        table(
            ["machine", "scipy loop", "auv.simulate cold, median (range)", "warm",
             "ratio, cold (range)", "ratio, warm", "cold / warm", "then every column",
             "ratio, cold with every column"],
            rows,
        )
    )  # fmt: skip
    if args.load:
        for kind in ("cold", "warm"):
            q, b = median(quiet[kind]), median(busy[kind])
            print(
                f"\n{kind} call under load: {fmt_time(b)} against {fmt_time(q)} quiet, {b / q:.2f}×"
            )
    nfev = int(quiet["nfev"][0])
    print(f"\n{args.rounds} rounds; nfev {nfev} on both sides, final states within rtol·|y| + atol")


if __name__ == "__main__":
    main()
