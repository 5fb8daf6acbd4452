"""Environment steps per second of ``auv.gym``: one vehicle, a vector of vehicles, and the same
loop stepped through ``auv.simulate`` calls.

* ``PathFollowEnv.step`` with the baseline policy's actions (each step a Rust call);
* ``PathFollowVectorEnv(n).step`` for n = 16 and 256, vehicle-steps per second (one Rust call
  per step of all n);
* ``TrackEnv.step`` on book-4.3 with its §4.3 law (the kinematic vehicle, ``dt = 0.01 s``),
  and ``TrackVectorEnv(16).step``;
* the loop a user without the environment writes: one ``auv.simulate`` of the line-of-sight
  scenario over ``dt`` from the vehicle's pose per step (the scenario's own guidance flies it;
  the step cannot take an outside action, so it bounds what such a loop costs from below).

Each configuration runs ``--repeat`` times in this process, alternating, after a warm-up; the
table gives the median and the range.

Usage (after ``pip install '.[test]'``)::

    python bench/gym.py            # 2000 steps a configuration, 5 repetitions
    python bench/gym.py --quick    # 200 steps, 2 repetitions
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import auv  # noqa: E402
from auv.gym import (  # noqa: E402
    BaselinePolicy,
    PathFollowEnv,
    PathFollowVectorEnv,
    TrackEnv,
    TrackVectorEnv,
)
from common import machine, table  # noqa: E402

SCENARIO = "remus100-waypoints-ilos"
DT = 0.1


def looped(env: PathFollowEnv | TrackEnv, steps: int) -> float:
    """Steps per second of `env` under its baseline, restarting episodes as they end."""
    policy = BaselinePolicy(env)
    obs, _ = env.reset(seed=0)
    start = time.perf_counter()
    for _ in range(steps):
        obs, _, terminated, truncated, _ = env.step(policy(obs))
        if terminated or truncated:
            obs, _ = env.reset()
    return steps / (time.perf_counter() - start)


def vector(n: int, steps: int, kinematic: bool = False) -> float:
    env = TrackVectorEnv(n) if kinematic else PathFollowVectorEnv(n, SCENARIO, dt=DT)
    obs, _ = env.reset(seed=0)
    policy = BaselinePolicy(env)
    start = time.perf_counter()
    for _ in range(steps):
        obs, *_ = env.step(policy(obs))
    return n * steps / (time.perf_counter() - start)


def simulate_loop(steps: int) -> float:
    d = auv.Scenario.builtin(SCENARIO).to_dict()
    d["time"].update(start=0.0, end=DT, step=DT)
    q = np.array(d["initial"]["q"], dtype=float)
    start = time.perf_counter()
    for _ in range(steps):
        d["initial"]["q"] = q.tolist()
        r = auv.simulate(d)
        q = r.q[-1]
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and repetitions")
    parser.add_argument("--repeat", type=int, default=None, help="repetitions (default 5)")
    args = parser.parse_args()
    steps = 200 if args.quick else 2000
    repeat = args.repeat or (2 if args.quick else 5)
    runs = {
        "PathFollowEnv.step": lambda: looped(PathFollowEnv(SCENARIO, dt=DT), steps),
        "PathFollowVectorEnv(16).step": lambda: vector(16, steps // 4),
        "PathFollowVectorEnv(256).step": lambda: vector(256, max(steps // 40, 5)),
        "auv.simulate over dt, per step": lambda: simulate_loop(steps // 4),
        "TrackEnv.step (book-4.3, body inputs, dt = 0.01 s)": lambda: looped(TrackEnv(), steps),
        "TrackVectorEnv(16).step (the same)": lambda: vector(16, steps // 4, kinematic=True),
    }
    for run in runs.values():
        run()  # warm-up
    rates: dict[str, list[float]] = {k: [] for k in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            rates[name].append(run())
    print(table(["", ""], machine()))
    print()
    rows = []
    for name, r in rates.items():
        m = np.median(r)
        rows.append([name, f"{m:,.0f}", f"{min(r):,.0f}–{max(r):,.0f}", f"{1e6 / m:.1f} µs"])
    print(table(["loop", "vehicle-steps/s (median)", "range", "per vehicle-step"], rows))


if __name__ == "__main__":
    main()
