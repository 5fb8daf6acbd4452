"""Ctrl-C during a run: auv.simulate, auv.simulate_many and auv.monte_carlo stop within
milliseconds and raise KeyboardInterrupt with what they computed."""

from __future__ import annotations

import _thread
import contextlib
import signal
import threading
import time
from collections.abc import Iterator

import auv
import pytest


def stalled_remus() -> auv.Scenario:
    """10⁶ m from its reference the 6-DOF vehicle is commanded absurd speeds: the step size
    collapses and a run would take minutes to fail, with the GIL released all along."""
    d = auv.Scenario.builtin("remus100-4.3").to_dict()
    d["reference"]["origin"] = [-1e6, 0.0, 1.0]
    return auv.Scenario.from_dict(d)


@contextlib.contextmanager
def ctrl_c_after(seconds: float) -> Iterator[None]:
    """Ctrl-C (``interrupt_main``, what the signal handler does) after `seconds`; the block
    must have ended, by the KeyboardInterrupt, within 5 s.

    Python's own SIGINT handler is installed for the block: where the test run started with
    SIGINT ignored (a background job of a shell without job control, or ``nohup``), Python
    leaves it ignored and ``interrupt_main`` does nothing."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(seconds, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert time.perf_counter() - start < 5.0


@pytest.mark.parametrize("t_eval", [None, [0.0, 10.0]], ids=["grid", "end points"])
def test_ctrl_c_stops_a_run_whose_step_size_collapsed(t_eval: list[float] | None) -> None:
    # Stopped within milliseconds, as a KeyboardInterrupt carrying what was computed.
    with ctrl_c_after(0.5), pytest.raises(KeyboardInterrupt) as info:
        auv.simulate(stalled_remus(), t_eval=t_eval)
    r = info.value.result
    assert not r.success and len(r.t) <= 1 and "interrupted" in r.message


def test_ctrl_c_stops_simulate_many_and_keeps_what_it_computed() -> None:
    stalled, fine = stalled_remus(), auv.Scenario.builtin("book-4.3")
    with ctrl_c_after(0.5), pytest.raises(KeyboardInterrupt) as info:
        auv.simulate_many([stalled, stalled, fine, fine], threads=2)
    first, second, *rest = info.value.results
    for e in (first, second):
        assert isinstance(e, auv.IntegrationError) and "interrupted" in str(e)
        assert len(e.result.t) <= 1
    assert rest == [None, None]


def test_ctrl_c_stops_a_monte_carlo_study_and_keeps_what_it_computed() -> None:
    with ctrl_c_after(0.5), pytest.raises(KeyboardInterrupt) as info:
        auv.monte_carlo(stalled_remus(), runs=6, threads=2)
    r = info.value.result
    assert len(r) == 6 and r.failed.all()
    assert all("interrupted" in str(e) for e in r.errors)
