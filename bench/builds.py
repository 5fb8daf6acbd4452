"""One ``auv.simulate`` call of book-4.3 in two builds of the package, side by side.

Each build runs in a worker process of its own interpreter (two builds of one extension cannot
share a process); the workers time blocks of calls in turn, on request, so that both see the
same machine state. Measured quiet and with ``--load`` busy processes competing for the cores
(a user's Monte Carlo, a notebook, CI), for the scenario's 1001 samples, 64 samples and the two
end points, back to back and after 20 ms of the caller's own work.

Usage, with a build of another commit in a second environment::

    git worktree add /tmp/auv-old <commit>
    python3 -m venv /tmp/old && /tmp/old/bin/pip install /tmp/auv-old
    python bench/builds.py --a /tmp/old/bin/python --b .venv/bin/python --load 8
"""

from __future__ import annotations

import argparse
import multiprocessing
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import fmt_time, median, table  # noqa: E402

OUTPUTS = {"1001": None, "64": 64, "2": 2}
GAPS = (("back to back", 0.0), ("after 20 ms busy", 20e-3))


def busy(seconds: float) -> None:
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        pass


def worker() -> None:
    """Answers `calls gap output` lines with the seconds of each call, on one line."""
    import auv
    import numpy as np

    scenario = auv.Scenario.builtin("book-4.3-approximate-linearization")
    auv.simulate(scenario)
    print(auv.__version__, flush=True)
    for line in sys.stdin:
        calls, gap, output = line.split()
        n = OUTPUTS[output]
        t_eval = None if n is None else np.linspace(0.0, 10.0, n)
        times = []
        for _ in range(int(calls)):
            busy(float(gap))
            t0 = time.perf_counter()
            auv.simulate(scenario, t_eval=t_eval)
            times.append(time.perf_counter() - t0)
        print(" ".join(f"{t:.9f}" for t in times), flush=True)


def spin() -> None:
    while True:
        pass


def start(python: str) -> subprocess.Popen[str]:
    p = subprocess.Popen(
        [python, __file__, "--worker"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert p.stdout is not None
    p.stdout.readline()
    return p


def ask(p: subprocess.Popen[str], calls: int, gap: float, output: str) -> list[float]:
    assert p.stdin is not None and p.stdout is not None
    p.stdin.write(f"{calls} {gap} {output}\n")
    p.stdin.flush()
    return [float(x) for x in p.stdout.readline().split()]


def measure(workers: dict[str, subprocess.Popen[str]], rounds: int, load: int) -> list[list]:
    rows = []
    for output in OUTPUTS:
        for between, gap in GAPS:
            per = 10 if gap else 40
            times: dict[str, list[float]] = {k: [] for k in workers}
            for _ in range(rounds):
                for name, p in workers.items():
                    times[name] += ask(p, per, gap, output)[1:]  # the block's first call: warm-up
            meds = {k: median(v) for k, v in times.items()}
            p90 = {k: sorted(v)[int(0.9 * len(v))] for k, v in times.items()}
            a, b = workers
            rows.append(
                [
                    f"{load} busy" if load else "quiet",
                    output,
                    between,
                    f"{fmt_time(meds[a])} ({fmt_time(p90[a])})",
                    f"{fmt_time(meds[b])} ({fmt_time(p90[b])})",
                    f"{meds[a] / meds[b]:.2f}",
                ]
            )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--a", help="the Python of build A (e.g. the previous commit)")
    ap.add_argument("--b", default=sys.executable, help="the Python of build B")
    ap.add_argument("--label-a", default="A")
    ap.add_argument("--label-b", default="B")
    ap.add_argument("--rounds", type=int, default=8, help="alternating blocks per figure")
    ap.add_argument("--load", type=int, default=0, help="also measure under this many spinners")
    args = ap.parse_args()
    if args.worker:
        worker()
        return
    if not args.a:
        ap.error("--a is required")
    workers = {args.label_a: start(args.a), args.label_b: start(args.b)}
    rows = measure(workers, args.rounds, 0)
    if args.load:
        spinners = [multiprocessing.Process(target=spin, daemon=True) for _ in range(args.load)]
        for s in spinners:
            s.start()
        try:
            rows += measure(workers, args.rounds, args.load)
        finally:
            for s in spinners:
                s.terminate()
    for p in workers.values():
        assert p.stdin is not None
        p.stdin.close()
        p.wait()
    a, b = args.label_a, args.label_b
    print(
        table(
            ["machine", "samples", "between calls", f"{a}: median (p90)", f"{b}: median (p90)",
             f"{a} / {b}"],
            rows,
        )
    )  # fmt: skip


if __name__ == "__main__":
    main()
