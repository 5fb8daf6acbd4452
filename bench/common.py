"""Timing and reporting helpers of the benchmark scripts."""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import time
from typing import Callable

import numpy as np


def clock(fun: Callable[[], object]) -> tuple[float, object]:
    """Wall time (s) of one call of ``fun`` and its value."""
    start = time.perf_counter()
    value = fun()
    return time.perf_counter() - start, value


def alternate(
    funs: dict[str, Callable[[], object]], reps: int, inner: dict[str, int] | None = None
) -> dict[str, list[float]]:
    """Runs each function in turn, ``reps`` rounds, and returns the times per call (s).

    ``inner[name]`` calls of a fast function are timed together in each round (the time is
    divided by it), so that the rounds of a slow and a fast function take similar time.
    """
    inner = inner or {}
    times: dict[str, list[float]] = {k: [] for k in funs}
    for _ in range(reps):
        for name, fun in funs.items():
            n = inner.get(name, 1)
            start = time.perf_counter()
            for _ in range(n):
                fun()
            times[name].append((time.perf_counter() - start) / n)
    return times


def median(xs: list[float]) -> float:
    return statistics.median(xs)


def spread(xs: list[float]) -> str:
    """``median (min–max)`` in the best unit."""
    return f"{fmt_time(median(xs))} ({fmt_time(min(xs))}–{fmt_time(max(xs))})"


def fmt_time(s: float) -> str:
    if s >= 1.0:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.2f} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.1f} µs"
    return f"{s * 1e9:.0f} ns"


def table(header: list[str], rows: list[list[object]]) -> str:
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def rss_bytes() -> int:
    """Current resident set size of this process (Linux /proc)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE")


def load_average() -> str:
    return "{:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def machine() -> list[list[object]]:
    """nproc, CPU model, versions."""
    import auv
    import scipy

    return [
        ["nproc", os.cpu_count()],
        ["CPU", cpu_name()],
        ["load average (1, 5, 15 min) at start", load_average()],
        ["python", platform.python_version()],
        ["numpy", np.__version__],
        ["scipy", scipy.__version__],
        ["auv", auv.__version__],
        ["rustc", rustc_version()],
    ]


def cpu_name() -> str:
    """The CPU as /proc/cpuinfo names it, with its family and model and widest vector unit
    (a virtual machine often shows only "AMD EPYC" or "Intel Xeon Processor")."""
    fields: dict[str, str] = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if not line.strip():
                    break
                key, _, value = line.partition(":")
                fields[key.strip()] = value.strip()
    except OSError:
        return "?"
    flags = fields.get("flags", "").split()
    simd = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE2"
    return (
        f"{fields.get('model name', '?')} (family {fields.get('cpu family', '?')}, "
        f"model {fields.get('model', '?')}, {simd})"
    )


def rustc_version() -> str:
    try:
        rustc = subprocess.run(
            ["rustc", "--version"], capture_output=True, text=True, check=False
        ).stdout.strip()
    except OSError:
        rustc = ""
    return rustc or "?"
