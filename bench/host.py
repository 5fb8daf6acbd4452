"""How much of the machine the benchmarks get: cores two busy processes obtain, how fast each
runs against one alone, the kernel's CPU pressure."""

from __future__ import annotations

import time

from common import median


def _burn(seconds: float) -> float:
    """CPU time a busy loop obtains in `seconds` of wall time."""
    start, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        pass
    return time.process_time() - c0


def available_cores(seconds: float = 1.0) -> float:
    """How many cores two busy processes obtain right now (2.0 on an idle 2-core machine)."""
    import multiprocessing

    with multiprocessing.get_context("fork").Pool(2) as pool:
        return sum(pool.map(_burn, [seconds, seconds])) / seconds


def _spin(seconds: float) -> int:
    """Iterations of a busy loop in `seconds` of wall time."""
    start, n = time.perf_counter(), 0
    while time.perf_counter() - start < seconds:
        n += 1
    return n


def pair_speed(seconds: float = 0.2, rounds: int = 5) -> float:
    """How fast each of two busy processes runs, against one alone (1.0 when the two cores are
    independent; lower when the host shares them, as hyperthreads of one core would be).

    The median over `rounds` of one alone, the two together, one alone again: the speed of one
    busy process on this host moves by up to 3× from one second to the next.
    """
    import multiprocessing

    ratios = []
    with multiprocessing.get_context("fork").Pool(2) as pool:
        for _ in range(rounds):
            before = pool.apply(_spin, (seconds,))
            pair = pool.map(_spin, [seconds, seconds])
            after = pool.apply(_spin, (seconds,))
            ratios.append(sum(pair) / (before + after))
    return median(ratios)


def cpu_pressure() -> str:
    """The kernel's CPU pressure (share of time runnable tasks waited for a CPU), if known."""
    try:
        with open("/proc/pressure/cpu") as f:
            some = f.readline().split()
        return f"{some[1]} {some[2]} (% waiting, 10 s / 60 s)"
    except (OSError, IndexError):
        return "unknown"
