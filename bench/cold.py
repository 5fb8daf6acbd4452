"""Where a cold call's time goes: how much more a call costs after the caller has spent some
time elsewhere, for `auv` calls and for code that is not ours, side by side in one process.

Before each timed call the process spins on `time.perf_counter` (no memory traffic) or sleeps
for a while; the table gives the median call after each pause. A cost that grows with the
pause for every workload, ours or not, is the host's (caches and TLBs refilled after other
work ran on the core), not something a call can remove.

Usage (after ``pip install '.[test]'``)::

    python bench/cold.py               # 31 calls a cell
    python bench/cold.py --calls 11    # quicker
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

sys.path.insert(0, str(Path(__file__).resolve().parent))

import auv  # noqa: E402
import numpy as np  # noqa: E402
from common import fmt_time, machine, median, table  # noqa: E402

PAUSES_MS = (0.2, 1.0, 5.0, 20.0)


def spin(ms: float) -> None:
    end = time.perf_counter() + ms / 1000.0
    while time.perf_counter() < end:
        pass


def workloads() -> dict[str, object]:
    book = auv.Scenario.builtin("book-4.3")
    spec = book.to_dict()
    spec["time"].update(end=0.01, step=0.01)
    one_step = auv.Scenario.from_dict(spec)
    q = np.zeros(6)
    doc = {"a": list(range(2000))}
    return {
        "`auv.simulate(book-4.3)`, 1001 samples": lambda: auv.simulate(book),
        "`auv.simulate`, one step": lambda: auv.simulate(one_step),
        "`auv.transforms.to_power` of one state": lambda: auv.transforms.to_power(q),
        "`json.dumps` of 2000 integers (not ours)": lambda: json.dumps(doc),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--calls", type=int, default=31)
    args = ap.parse_args()
    print("# A call after a pause: spinning or asleep, then one timed call\n")
    print(table(["", ""], machine()))
    print()
    rows = []
    for name, fun in workloads().items():
        cells = [name]
        for pause in (spin, time.sleep):
            for ms in PAUSES_MS:
                times = []
                for _ in range(args.calls):
                    if pause is spin:
                        spin(ms)
                    else:
                        time.sleep(ms / 1000.0)
                    start = time.perf_counter()
                    fun()
                    times.append(time.perf_counter() - start)
                cells.append(fmt_time(median(times)))
        rows.append(cells)
    heads = ["call"]
    heads += [f"after {k} {ms:g} ms" for k in ("spinning", "sleeping") for ms in PAUSES_MS]
    print(table(heads, rows))
    print(f"\nmedian of {args.calls} calls a cell")


if __name__ == "__main__":
    main()
