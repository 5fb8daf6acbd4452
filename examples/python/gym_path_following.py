"""Random actions and the mission's own guidance through one Gymnasium loop.

``auv/PathFollow-v0`` is the actuated REMUS 100 following the waypoints of the built-in
``remus100-waypoints-ilos`` in its 0.29 m/s current, commanding its propeller and fins. The
same loop runs a random policy and :class:`auv.gym.BaselinePolicy` (the scenario's line-of-
sight guidance, velocity loop and allocation) over five seeded episodes each, and prints their
returns, the distance flown along the path and how the episodes ended: the baseline is the
score a learned policy is compared with.

Usage: python gym_path_following.py   (needs auv[gym])
"""

from __future__ import annotations

from collections import Counter
from typing import Any, Callable

import auv.gym  # noqa: F401  (registers auv/PathFollow-v0)
import gymnasium
import numpy as np


def episode(
    env: gymnasium.Env, policy: Callable[[Any], Any], seed: int
) -> tuple[float, float, str]:
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        if terminated or truncated:
            return total, info["s"], info.get("reason", "time limit")


env = gymnasium.make("auv/PathFollow-v0")
env.action_space.seed(0)
policies = {
    "random": lambda obs: env.action_space.sample(),
    "baseline (LOS guidance)": auv.gym.BaselinePolicy(env),
}
length = env.unwrapped._fleet.task.path_length
print(f"path of {length:.0f} m; 5 episodes each, starts up to 10 m and 20 deg off\n")
for name, policy in policies.items():
    results = [episode(env, policy, seed) for seed in range(5)]
    returns = np.array([r for r, _, _ in results])
    flown = np.array([s for _, s, _ in results])
    ends = Counter(reason for _, _, reason in results)
    print(
        f"{name:24s} return {returns.mean():8.1f} ± {returns.std():6.1f}   "
        f"flown {flown.mean():6.0f} m   ended: {dict(ends)}"
    )
