"""Validation of scenario parts (references, controllers) by the core's scenario reader.

A part is checked by reading a minimal scenario that contains it: the core owns every rule,
this module only turns the :class:`auv.ScenarioError` naming ``"<table>.<key>"`` into a
:class:`ValueError` naming the parameter.
"""

from __future__ import annotations

from typing import Any

from auv._auv import Scenario, ScenarioError

_TRACKING_CONTROLLER = {"kind": "approximate-linearization", "poles": [-1.0] * 6}
_REFERENCE = {"kind": "sinusoid", "amplitude": 1.0, "omega": 1.0}


def check(
    table: str,
    part: dict[str, Any],
    *,
    tracking: bool = True,
    model: dict[str, Any] | None = None,
) -> None:
    """Raise ValueError naming the parameter when `part` is not a valid ``[table]``."""
    spec: dict[str, Any] = {
        "name": "check",
        "controller": _TRACKING_CONTROLLER,
        "initial": {"chained": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]},
        "time": {"start": 0.0, "end": 1.0},
    }
    if tracking:
        spec["reference"] = _REFERENCE
    if model is not None:
        spec["model"] = model
    spec[table] = part
    try:
        Scenario.from_dict(spec)
    except ScenarioError as e:
        key = e.key or table
        name = key.split(".", 1)[1] if key.startswith(table + ".") else key
        raise ValueError(f"{name}: {e.message}") from None


def floats(values: Any, n: int, name: str) -> list[float]:
    """`values` as a list of `n` floats, or ValueError naming `name`."""
    try:
        out = [float(v) for v in values]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {n} numbers, got {values!r}") from None
    if len(out) != n:
        raise ValueError(f"{name}: expected {n} numbers, got {len(out)}")
    return out
