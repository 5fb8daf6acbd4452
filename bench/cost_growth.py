"""Time and peak memory of one run against the simulated time and the output rate: `auv run`
(recording an MCAP file) and `auv.simulate` (a Result in memory), for the kinematic loop
(book-4.3) and the REMUS 100 6-DOF loop (remus100-4.3).

Each point runs in a fresh process, whose peak resident memory GNU time reports when it ends.
The recorder streams: its memory should not grow with the run; a Result holds every sample: its
memory grows with their number, its time with both. `auv run` is timed as a command (its start
included); `auv.simulate` as the call, inside its process.

Usage (after ``pip install '.[test]'`` and ``cargo build --release -p auv-cli``)::

    python bench/cost_growth.py               # horizons 10 s – 10⁵ s at 10 Hz, rates at 1000 s
    python bench/cost_growth.py --quick       # up to 10³ s
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import fmt_time, machine, table  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ("book-4.3-approximate-linearization", "remus100-4.3-approximate-linearization")
SIMULATE = """
import sys, time, auv
s = auv.Scenario.builtin(sys.argv[1]).to_dict()
s["time"].update(end=float(sys.argv[2]), step=float(sys.argv[3]))
s = auv.Scenario.from_dict(s)
start = time.perf_counter()
r = auv.simulate(s)
seconds = time.perf_counter() - start
assert r.success, r.message
print(len(r.t), seconds)
"""


def measured(cmd: list[str]) -> tuple[float, int, str]:
    """Wall time, peak RSS (bytes) and stdout of `cmd` run in a fresh process.

    The peak comes from GNU time (`/usr/bin/time -f %M`): a child forked from this Python
    process would count this process's memory, which it holds until it execs.
    """
    start = time.perf_counter()
    proc = subprocess.run(
        ["/usr/bin/time", "-f", "%M", *cmd], capture_output=True, text=True, check=False
    )
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {proc.stderr.strip()}")
    peak_kib = int(proc.stderr.strip().splitlines()[-1])
    return wall, peak_kib * 1024, proc.stdout


def point(auv_bin: Path, name: str, end: float, step: float, tmp: Path) -> list[object]:
    path = tmp / "run.mcap"
    settings = ["--set", f"time.end={end}", "--set", f"time.step={step}"]
    wall_run, rss_run, _ = measured([str(auv_bin), "run", name, *settings, "-o", str(path), "-q"])
    size = path.stat().st_size
    path.unlink()
    _, rss_sim, out = measured([sys.executable, "-c", SIMULATE, name, str(end), str(step)])
    samples, wall_sim = int(out.split()[0]), float(out.split()[1])
    return [
        f"{end:g} s",
        f"{step:g} s",
        f"{samples:,}",
        fmt_time(wall_run),
        f"{fmt_time(wall_run / end)}",
        f"{rss_run / 2**20:.1f} MiB",
        f"{size / 2**20:.1f} MiB",
        fmt_time(wall_sim),
        f"{rss_sim / 2**20:.1f} MiB",
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="horizons up to 10³ s")
    args = ap.parse_args()
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    auv_bin = target / "release" / "auv"
    if not auv_bin.exists():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "auv-cli"], cwd=ROOT, check=True)
    horizons = (10.0, 100.0, 1000.0) if args.quick else (10.0, 100.0, 1000.0, 1e4, 1e5)
    print("# Cost growth (bench/cost_growth.py)\n")
    print(table(["", ""], machine()))
    header = ["simulated time", "output step", "samples", "auv run", "per simulated s",
              "auv run peak RSS", "MCAP file", "auv.simulate", "auv.simulate peak RSS"]  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        for name in SCENARIOS:
            print(f"\n## {name}: against the simulated time, 10 Hz output\n")
            long = horizons if name.startswith("book") else horizons[:-1]
            rows = [point(auv_bin, name, end, 0.1, Path(tmp)) for end in long]
            print(table(header, rows))
            print(f"\n## {name}: against the output rate, 1000 s\n")
            rows = [point(auv_bin, name, 1000.0, step, Path(tmp)) for step in (1.0, 0.1, 0.01)]
            print(table(header, rows))


if __name__ == "__main__":
    main()
