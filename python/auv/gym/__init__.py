"""Gymnasium environments over the Rust closed loop (``pip install auv[gym]``).

==================================  ==========================================================
environment                         task
==================================  ==========================================================
:class:`PathFollowEnv`              the actuated REMUS 100 follows a line-of-sight scenario's
                                    ``[mission]`` path (in its current) on its propeller and fins
:class:`PathFollowVectorEnv`        the same for many vehicles, stepped in one Rust call
:class:`TrackEnv`                   the book's kinematic vehicle (body or chained inputs)
                                    tracking a scenario's reference, or stabilizing (§4.5)
:class:`TrackVectorEnv`             the same for many vehicles, stepped in one Rust call
==================================  ==========================================================

The environments are registered with Gymnasium as ``auv/PathFollow-v0`` (also for
``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``) and ``auv/Track-v0``
(likewise).
:class:`BaselinePolicy` is the scenario's own controller as a policy: the score a learned
policy is compared with.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as e:  # pragma: no cover - exercised without the extra
    raise ImportError(
        "auv.gym needs Gymnasium: pip install 'auv[gym]' (or pip install gymnasium)"
    ) from e

from auv.gym.kinematic import TrackEnv, TrackVectorEnv
from auv.gym.path_following import (
    OBSERVATION_NAMES,
    BaselinePolicy,
    PathFollowEnv,
    PathFollowVectorEnv,
)

__all__ = [
    "OBSERVATION_NAMES",
    "BaselinePolicy",
    "PathFollowEnv",
    "PathFollowVectorEnv",
    "TrackEnv",
    "TrackVectorEnv",
]

if "auv/PathFollow-v0" not in gymnasium.registry:
    gymnasium.register(
        id="auv/PathFollow-v0",
        entry_point="auv.gym.path_following:PathFollowEnv",
        vector_entry_point="auv.gym.path_following:PathFollowVectorEnv",
    )
if "auv/Track-v0" not in gymnasium.registry:
    gymnasium.register(
        id="auv/Track-v0",
        entry_point="auv.gym.kinematic:TrackEnv",
        vector_entry_point="auv.gym.kinematic:TrackVectorEnv",
    )
