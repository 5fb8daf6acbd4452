"""``auv.transforms`` on 10⁶ states against numpy: a copy of the array (the memory floor) and
the chained form written in vectorized numpy."""

from __future__ import annotations

import auv
import numpy as np
from common import alternate, median, spread, table


def numpy_to_chained(q: np.ndarray) -> np.ndarray:
    """The chained form (3.23) vectorized in numpy: the best a numpy user can do."""
    th, psi = q[:, 4], q[:, 5]
    beta = -np.arctan(np.tan(0.5 * psi) * np.tan(0.5 * th))
    return np.stack(
        [
            q[:, 0],
            np.tan(psi),
            q[:, 1],
            -np.tan(th) / np.cos(psi),
            q[:, 2],
            np.tan(0.5 * q[:, 3] + beta),
        ],
        axis=1,
    )


def transforms(n: int, reps: int) -> None:
    print(f"\n## auv.transforms on N = {n:.0e} states (C-contiguous float64)\n")
    rng = np.random.default_rng(3)
    q = np.column_stack([rng.normal(size=(n, 3)), rng.uniform(-1.2, 1.2, size=(n, 3))])
    x = auv.transforms.to_chained(q)
    v = rng.normal(size=(n, 4))
    u = auv.transforms.chained_inputs(q, v)
    p = auv.transforms.to_power(x)
    out = np.empty_like(q)
    cases = {
        "to_chained": lambda: auv.transforms.to_chained(q),
        "from_chained": lambda: auv.transforms.from_chained(x),
        "chained_inputs": lambda: auv.transforms.chained_inputs(q, v),
        "body_inputs": lambda: auv.transforms.body_inputs(q, u),
        "to_power": lambda: auv.transforms.to_power(x),
        "from_power": lambda: auv.transforms.from_power(p),
        "to_chained, out= (reused)": lambda: auv.transforms.to_chained(q, out=out),
        "from_chained, out= (reused)": lambda: auv.transforms.from_chained(x, out=out),
        "numpy: q.copy() (memory floor)": lambda: q.copy(),
        "numpy: np.copyto(out, q) (floor with out=)": lambda: np.copyto(out, q),
        "numpy: to_chained vectorized": lambda: numpy_to_chained(q),
    }
    times = alternate(cases, reps)
    assert np.allclose(numpy_to_chained(q), x, rtol=0, atol=1e-9)
    # Each call against the copy of the same round: the host's phase moves both together.
    copy = times["numpy: q.copy() (memory floor)"]
    rows = [
        [
            name,
            spread(ts),
            f"{median(ts) / n * 1e9:.1f} ns",
            f"{median([t / c for t, c in zip(ts, copy, strict=True)]):.2f}×",
        ]
        for name, ts in times.items()
    ]
    print(
        table(
            ["call", "time (median, min–max)", "per state", "against the copy (per round, median)"],
            rows,
        )
    )
