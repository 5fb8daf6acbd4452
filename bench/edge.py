"""The latency of one ``auv.simulate`` call of book-4.3, and the cost of the Python edge.

``edge`` times the calls (1001 samples and the two end points; back to back and after 1 or
20 ms of the caller's own work): min, median, p99 and the calls over 2 ms, the table of
``cargo bench -p auv-core --bench call_latency`` for the same run in Rust.

``edge_interleaved`` alternates blocks of those calls with blocks of the same run in Rust,
timed by ``call_latency -- --serve`` (started here with cargo), so that both sides see the
same machine; the difference of the medians is the cost of the edge. The first call of each
block is not counted on either side, and the busy gap spins on the clock on both sides.
"""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

import auv
from common import fmt_time, median, table

GAPS = (("nothing", 0.0, 1000), ("1 ms busy", 1e-3, 300), ("20 ms busy", 20e-3, 100))
OUTPUTS = (("1001 samples", None, "all"), ("2 end points", [0.0, 10.0], "ends"))


def busy(seconds: float) -> None:
    """Spin for `seconds`: the caller's own work between two calls."""
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        pass


def edge(scale: float) -> None:
    """Latency of one `auv.simulate` call: min, median, p99, calls over 2 ms."""
    print("\n## One `auv.simulate` call of book-4.3\n")
    scenario = auv.Scenario.builtin("book-4.3-approximate-linearization")
    rows = []
    for output, t_eval, _ in OUTPUTS:
        for between, gap, reps in GAPS:
            reps = max(20, int(reps * scale))
            times = []
            for _ in range(reps):
                busy(gap)
                t0 = time.perf_counter()
                auv.simulate(scenario, t_eval=t_eval)
                times.append(time.perf_counter() - t0)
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
                ]
            )
    print(
        table(
            ["`auv.simulate`, output", "between calls", "calls", "min", "median", "p99",
             "over 2 ms"],
            rows,
        )
    )  # fmt: skip


BLOCK_GAPS = (("nothing", 0.0, 25), ("1 ms busy", 1e-3, 20), ("20 ms busy", 20e-3, 8))


def edge_interleaved(scale: float) -> None:
    """The calls of `edge`, alternating in blocks with the same run in Rust."""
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
    rows = []
    for output, t_eval, which in OUTPUTS:
        for between, gap, per in BLOCK_GAPS:
            rust: list[float] = []
            python: list[float] = []
            for _ in range(max(4, int(12 * scale))):
                server.stdin.write(f"{per + 1} {gap} {which}\n")
                server.stdin.flush()
                reply = server.stdout.readline().split()
                if not reply:
                    print(f"`{' '.join(cmd)}` ended early: skipped")
                    return
                rust += [float(x) for x in reply[1:]]
                for i in range(per + 1):
                    busy(gap)
                    t0 = time.perf_counter()
                    auv.simulate(scenario, t_eval=t_eval)
                    if i:
                        python.append(time.perf_counter() - t0)
            r, p = median(rust), median(python)
            rows.append(
                [
                    output,
                    between,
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
            ["output", "between calls", "calls per side", "Rust median (min)",
             "`auv.simulate` median (min)", "difference of medians"],
            rows,
        )
    )  # fmt: skip
