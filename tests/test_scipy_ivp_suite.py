"""scipy's own ``solve_ivp`` tests, unmodified, with ``method="RK45"`` sent to ``auv.integrate``.

The tests are scipy's ``scipy/integrate/_ivp/tests/test_ivp.py`` from the installed scipy.
A dispatcher replaces ``solve_ivp`` in that module: ``method="RK45"`` (the default) or
``scipy.integrate.RK45`` goes to :func:`auv.integrate`, every other method to scipy. Each test
below calls RK45 at least once, and the fixture fails a test in which no call reached auv, so
a test cannot pass by running scipy alone.
"""

from __future__ import annotations

from typing import Any

import auv
import pytest

suite = pytest.importorskip("scipy.integrate._ivp.tests.test_ivp")
scipy_integrate = pytest.importorskip("scipy.integrate")

# The tests of solve_ivp that run RK45 (the others test other methods, scipy's solver
# classes or its helpers). A parametrized test runs here for method="RK45" only.
APPLICABLE = [
    "test_duplicate_timestamps",
    "test_integration",
    "test_integration_complex",
    "test_events",
    "test_event_terminal_integer",
    "test_event_terminal_iv",
    "test_max_step",
    "test_first_step",
    "test_t_eval",
    "test_t_eval_dense_output",
    "test_t_eval_early_event",
    "test_no_integration",
    "test_empty",
    "test_array_rtol",
    "test_integration_zero_rhs",
    "test_args_single_value",
    "test_initial_state_finiteness",
    "test_zero_interval",
    "test_tbound_respected_small_interval",
    "test_tbound_respected_larger_interval",
    "test_tbound_respected_oscillator",
]

for _name in APPLICABLE:
    if hasattr(suite, _name):
        globals()[_name] = getattr(suite, _name)


@pytest.fixture
def num_parallel_threads() -> int:
    """scipy's fixture (from pytest-run-parallel): one thread."""
    return 1


@pytest.fixture(autouse=True)
def rk45_to_auv(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Any:
    """Sends RK45 calls to auv.integrate; fails the test if none was made."""
    if request.node.originalname not in APPLICABLE:
        yield
        return
    params = getattr(getattr(request.node, "callspec", None), "params", {})
    if params.get("method", "RK45") != "RK45":
        pytest.skip("another method: scipy's own test")
    calls = []
    scipy_solve_ivp = scipy_integrate.solve_ivp

    def solve_ivp(fun: Any, t_span: Any, y0: Any, method: Any = "RK45", *a: Any, **kw: Any) -> Any:
        if method == "RK45" or method is scipy_integrate.RK45:
            calls.append(method)
            return auv.integrate(fun, t_span, y0, method, *a, **kw)
        return scipy_solve_ivp(fun, t_span, y0, method, *a, **kw)

    monkeypatch.setattr(suite, "solve_ivp", solve_ivp)
    yield
    assert calls, "no RK45 call reached auv.integrate"


def test_the_applicable_tests_exist() -> None:
    missing = [n for n in APPLICABLE if not hasattr(suite, n)]
    assert not missing, f"not in this scipy's test_ivp.py: {missing}"
