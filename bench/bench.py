"""`auv` against a hand-written scipy closed loop, side by side in one process.

Usage (after ``pip install '.[test]'``, which builds the extension in release mode)::

    python bench/bench.py            # every section but edge
    python bench/bench.py --quick    # fewer repetitions and a 2,000-run batch
    python bench/bench.py --only scenarios,integrate --plot growth.png

Prints markdown tables (the figures of docs/benchmarks.md). The sections:

* ``verify``: the scipy right-hand sides equal the Rust ones (chained state, control and body
  inputs at every recorded sample of `auv.simulate`, and the trajectories);
* ``scenarios``: the book's scenarios A, B, C through ``auv.simulate`` and through
  ``scipy.integrate.solve_ivp(method="RK45")`` on the same equations, tolerances and output
  grid, run alternately; medians, the ratio, nfev of both, the final-state difference; and
  the scipy loop followed by the per-sample outputs a Result holds, computed in Python;
* ``integrate``: ``auv.integrate`` against ``solve_ivp`` on the same Python callables;
* ``batch``: ``auv.simulate_many`` of perturbed runs on 1 and 2 threads, memory per run and
  RSS across repeated batches; ``auv.monte_carlo`` of as many runs, runs per second and the
  memory a study holds;
* ``growth``: time against the simulated horizon and against the tolerance;
* ``transforms``: ``auv.transforms.*`` on 10⁶ states against numpy;
* ``edge``: the latency of one ``auv.simulate`` call, and the same calls alternating with the
  run in Rust (``bench/edge.py``).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

# OpenBLAS (loaded by numpy/scipy) would otherwise keep threads spinning on the cores that the
# runs below need; neither loop calls BLAS. Set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

sys.path.insert(0, str(Path(__file__).resolve().parent))

import closed_loops as cl  # noqa: E402
from batches import batch, monte_carlo  # noqa: E402
from common import load_average, machine, table  # noqa: E402
from edge import edge, edge_interleaved  # noqa: E402
from maps import transforms  # noqa: E402
from vs_scipy import growth, integrate, scenarios, verify  # noqa: E402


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
        monte_carlo(n_batch, 2 if args.quick else 3)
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
