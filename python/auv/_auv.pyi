"""Type stub of the compiled extension module ``auv._auv`` (private; use ``auv``).

Mirrors every name exported by ``crates/auv-py/src/lib.rs``.
"""

import os
from collections.abc import Iterable, Sequence
from typing import Any, Callable, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "AuvError",
    "DenseSolution",
    "DomainError",
    "IntegrationError",
    "KinematicTask",
    "MonteCarloResult",
    "Path",
    "PathTask",
    "Result",
    "Scenario",
    "SINGULARITY_KINDS",
    "SINGULARITY_TOL",
    "ScenarioError",
    "SingularityError",
    "__version__",
    "body_inputs",
    "chained_inputs",
    "controllability",
    "flat_chained",
    "flat_outputs",
    "from_chained",
    "from_power",
    "gramian",
    "integrate",
    "lie_algebra_rank",
    "lie_bracket",
    "linearize",
    "los_command",
    "monte_carlo",
    "scenarios",
    "simulate",
    "simulate_many",
    "to_chained",
    "to_power",
]

__version__: str
SINGULARITY_KINDS: list[str]
SINGULARITY_TOL: float

class AuvError(Exception): ...

class SingularityError(AuvError):
    kind: str
    quantity: str
    value: float
    time: float | None
    state: npt.NDArray[np.float64]
    index: int | None

class DomainError(AuvError, ValueError):
    map: str
    condition: str
    quantity: str
    value: float
    index: int | None

class IntegrationError(AuvError):
    time: float
    index: int | None

class ScenarioError(AuvError):
    path: str | None
    line: int | None
    key: str | None
    message: str
    index: int | None

def lie_bracket(q: npt.ArrayLike, i: int, j: int) -> npt.NDArray[np.float64]: ...
def lie_algebra_rank(q: npt.ArrayLike, max_length: int = 2) -> dict[str, Any]: ...
def linearize(
    q_d: npt.ArrayLike, v_d: npt.ArrayLike
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def controllability(a: npt.ArrayLike, b: npt.ArrayLike) -> dict[str, Any]: ...
def gramian(
    times: npt.ArrayLike,
    a: npt.ArrayLike,
    b: npt.ArrayLike,
    *,
    rtol: float = 1e-8,
    atol: float = 1e-10,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def to_chained(
    q: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]: ...
def from_chained(
    x: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]: ...
def chained_inputs(
    q: npt.ArrayLike, v: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]: ...
def body_inputs(
    q: npt.ArrayLike, u: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]: ...
def to_power(
    x: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]: ...
def from_power(
    p: npt.ArrayLike, *, out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]: ...

@final
class DenseSolution:
    @property
    def ts(self) -> npt.NDArray[np.float64]: ...
    @property
    def n_segments(self) -> int: ...
    def evaluate(self, t: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def evaluate_one(self, t: float) -> npt.NDArray[np.float64]: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...
    @staticmethod
    def _from_parts(
        ts: Sequence[float],
        t_old: Sequence[float],
        t_new: Sequence[float],
        y_old: Sequence[Sequence[float]],
        q: Sequence[Sequence[Sequence[float]]],
        dim: int,
    ) -> DenseSolution: ...

@final
class KinematicTask:
    def __new__(cls, scenario: Scenario, inputs: str = "body") -> KinematicTask: ...
    @property
    def q0(self) -> npt.NDArray[np.float64]: ...
    @property
    def t_span(self) -> tuple[float, float]: ...
    @property
    def tracks(self) -> bool: ...
    @property
    def has_baseline(self) -> bool: ...
    def reference(self, t: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def baseline(self, t: float, q: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def step(
        self, q: npt.ArrayLike, actions: npt.ArrayLike, dt: float
    ) -> tuple[npt.NDArray[np.float64], list[BaseException | None]]: ...

@final
class PathTask:
    def __new__(cls, scenario: Scenario) -> PathTask: ...
    @property
    def q0(self) -> npt.NDArray[np.float64]: ...
    @property
    def limits(self) -> tuple[float, float]: ...
    @property
    def path_length(self) -> float: ...
    @property
    def legs(self) -> int: ...
    @property
    def speed(self) -> float: ...
    def initial_state(
        self, q0: npt.ArrayLike, nu0: npt.ArrayLike | None = None
    ) -> tuple[npt.NDArray[np.float64], int]: ...
    def observe(self, states: npt.ArrayLike, legs: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def baseline(self, states: npt.ArrayLike, legs: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def step(
        self, states: npt.ArrayLike, legs: npt.ArrayLike, actions: npt.ArrayLike, dt: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64], list[BaseException | None]]: ...

@final
class Path:
    @staticmethod
    def from_waypoints(
        waypoints: npt.ArrayLike, turn_radius: float = 0.0, max_dive_angle: float = ...
    ) -> Path: ...
    @staticmethod
    def helix(
        center: npt.ArrayLike,
        radius: float,
        z_start: float,
        z_end: float,
        turns: float = 1.0,
        start_angle: float = 0.0,
        starboard: bool = True,
    ) -> Path: ...
    @staticmethod
    def survey(
        origin: npt.ArrayLike,
        course: float,
        length: float,
        width: float,
        spacing: float,
        depth: float | None = None,
        *,
        altitude: float | None = None,
        seabed: dict[str, Any] | None = None,
        starboard: bool = True,
        turn_radius: float = 0.0,
        max_dive_angle: float = ...,
    ) -> Path: ...
    @property
    def length(self) -> float: ...
    @property
    def segment_starts(self) -> npt.NDArray[np.float64]: ...
    @property
    def segments(self) -> list[dict[str, Any]]: ...
    def point(self, s: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def tangent(self, s: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def course(self, s: npt.ArrayLike) -> Any: ...
    def flight_path_angle(self, s: npt.ArrayLike) -> Any: ...
    def curvature(self, s: npt.ArrayLike) -> Any: ...
    def segment_at(self, s: float) -> int: ...
    def errors(self, s: npt.ArrayLike, p: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def closest(self, p: npt.ArrayLike) -> Any: ...

def los_command(
    lookahead: float,
    law: str,
    path_angle: npt.ArrayLike,
    error: npt.ArrayLike,
    state: npt.ArrayLike,
    gain: float | None = None,
) -> tuple[Any, Any]: ...
def flat_outputs(
    x: npt.ArrayLike, u: npt.ArrayLike, u1_rate: float, u4_rate: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def flat_chained(
    value: npt.ArrayLike, rate: npt.ArrayLike, accel: npt.ArrayLike
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def integrate(
    fun: Callable[[float, npt.NDArray[np.float64]], npt.ArrayLike],
    t_span: tuple[float, float],
    y0: npt.ArrayLike,
    *,
    rtol: float | npt.ArrayLike | None = None,
    atol: float | npt.ArrayLike | None = None,
    t_eval: npt.ArrayLike | None = None,
    max_step: float = ...,
    first_step: float | None = None,
    events: Sequence[Callable[..., float]] | None = None,
    dense_output: bool = False,
) -> dict[str, Any]: ...

@final
class Scenario:
    @staticmethod
    def from_toml(path: str | os.PathLike[str]) -> Scenario: ...
    @staticmethod
    def from_toml_str(text: str) -> Scenario: ...
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Scenario: ...
    @staticmethod
    def builtin(name: str) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def speed_bounds(self) -> tuple[float, float] | None: ...
    def to_dict(self) -> dict[str, Any]: ...
    def nominal(self) -> Scenario: ...
    def to_toml(self) -> str: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...

@final
class Result:
    @property
    def name(self) -> str: ...
    @property
    def t(self) -> npt.NDArray[np.float64]: ...
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def x(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def u(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def zeta(self) -> npt.NDArray[np.float64]: ...
    @property
    def q_ref(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def v_ref(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def x_ref(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def u_ref(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def q_error(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def x_error(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def u_error(self) -> npt.NDArray[np.float64] | None: ...
    # The 6-DOF quantities of a run on the REMUS 100 model (`[model] kind = "remus100"`);
    # None for the other models. On that model `v` is the kinematic controller's command
    # v_c = [v_x, w_x, w_y, w_z], which the actual [u, p, q, r] = nu[:, [0, 3, 4, 5]] follow.
    @property
    def nu(self) -> npt.NDArray[np.float64] | None:
        """Body velocity [u, v, w, p, q, r], shape (n, 6)."""
    @property
    def tau(self) -> npt.NDArray[np.float64] | None:
        """Generalized force [X, 0, 0, K, M, N] (N, N m), shape (n, 6)."""
    @property
    def sideslip(self) -> npt.NDArray[np.float64] | None:
        """Sideslip atan2(v, u) (rad), shape (n,)."""
    @property
    def angle_of_attack(self) -> npt.NDArray[np.float64] | None:
        """Angle of attack atan2(w, u) (rad), shape (n,)."""
    # The actuators of a REMUS 100 run with `[model.actuators]` (driven by its propeller and
    # fins); None for a run without them (the other models, and remus100 without the table).
    # Fins in the order [upper rudder, lower rudder, port stern plane, starboard stern plane].
    @property
    def shaft_speed(self) -> npt.NDArray[np.float64] | None:
        """Shaft speed n (rev/s), shape (n,)."""
    @property
    def fins(self) -> npt.NDArray[np.float64] | None:
        """Fin angles (rad), shape (n, 4)."""
    @property
    def shaft_speed_command(self) -> npt.NDArray[np.float64] | None:
        """The allocation's shaft-speed command (rev/s), shape (n,)."""
    @property
    def fin_commands(self) -> npt.NDArray[np.float64] | None:
        """The allocation's fin-angle commands (rad), shape (n, 4)."""
    @property
    def tau_wanted(self) -> npt.NDArray[np.float64] | None:
        """The velocity loop's wanted force on [X, K, M, N] (N, N m), shape (n, 4)."""
    @property
    def tau_achieved(self) -> npt.NDArray[np.float64] | None:
        """The actuators' force on [X, K, M, N] (N, N m), shape (n, 4)."""
    @property
    def saturated(self) -> npt.NDArray[np.bool_] | None:
        """Whether any actuator is at a limit (any flag of `saturation`), shape (n,)."""
    @property
    def saturation(self) -> npt.NDArray[np.bool_] | None:
        """Limits reached, shape (n, 9): shaft, 4 fin angles, 4 fin rates."""
    @property
    def time_saturated(self) -> float | None:
        """Seconds at a limit: the sum of t[i+1] - t[i] over the saturated samples i."""
    @property
    def path_s(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def segment(self) -> npt.NDArray[np.uint64] | None: ...
    @property
    def track_error(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def heading_d(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def pitch_d(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def law_states(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def altitude(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def tracking(self) -> bool: ...
    @property
    def status(self) -> int: ...
    @property
    def message(self) -> str: ...
    @property
    def success(self) -> bool: ...
    @property
    def stats(self) -> dict[str, int]: ...
    def to_mcap(self, path: str | os.PathLike[str]) -> dict[str, Any]: ...
    def plot(self, names: str | Sequence[str] | None = None) -> Any:
        """Figures of the run (:func:`auv.plot.of_result`): one for a name, else a dict."""
    def to_pandas(self) -> Any:  # a pandas.DataFrame (pandas is optional)
        """The run as a pandas DataFrame indexed by ``t``, the columns named as in the MCAP
        recording (``q.x``, ``error.chained.x3``, ``dynamics.nu.u``, ``actuators.shaft_rpm``).
        Needs pandas (``pip install 'auv[pandas]'``)."""
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...
    @staticmethod
    def _from_state(state: dict[str, Any]) -> Result: ...

def scenarios() -> list[str]: ...
def simulate(
    scenario: Scenario,
    *,
    rtol: float | None = None,
    atol: float | None = None,
    t_eval: npt.ArrayLike | None = None,
    reference: Callable[[float], Any] | None = None,
    ignore_errors: bool = False,
) -> Result: ...

@final
class MonteCarloResult:
    @property
    def scenario(self) -> str: ...
    def __len__(self) -> int: ...
    @property
    def q0(self) -> npt.NDArray[np.float64]: ...
    @property
    def final_error(self) -> npt.NDArray[np.float64]: ...
    @property
    def max_error(self) -> npt.NDArray[np.float64]: ...
    @property
    def integral_squared_error(self) -> npt.NDArray[np.float64]: ...
    @property
    def control_effort(self) -> npt.NDArray[np.float64]: ...
    @property
    def t_end(self) -> npt.NDArray[np.float64]: ...
    @property
    def nfev(self) -> npt.NDArray[np.uint64]: ...
    @property
    def added_mass_scale(self) -> npt.NDArray[np.float64]: ...
    @property
    def damping_scale(self) -> npt.NDArray[np.float64]: ...
    @property
    def failed(self) -> npt.NDArray[np.bool_]: ...
    @property
    def errors(self) -> list[BaseException | None]: ...
    def summary(self) -> dict[str, float]: ...
    def to_pandas(self) -> Any:  # a pandas.DataFrame (pandas is optional)
        """One row per run, indexed by ``run``, with the columns of ``auv monte-carlo
        --csv``. Needs pandas (``pip install 'auv[pandas]'``)."""
    def __reduce__(self) -> tuple[Any, tuple[str, list[Any]]]: ...
    @staticmethod
    def _from_rows(scenario: str, rows: list[Any]) -> MonteCarloResult: ...
    @staticmethod
    def _concat(parts: list[MonteCarloResult]) -> MonteCarloResult: ...

def monte_carlo(
    scenario: Scenario,
    *,
    runs: int = 100,
    seed: int = 0,
    initial_spread: Sequence[float] | None = None,
    mass_spread: float = 0.0,
    hydrodynamics_spread: float = 0.0,
    reseed_disturbances: bool = True,
    threads: int | None = None,
    part: tuple[int, int] | None = None,
) -> MonteCarloResult: ...
def simulate_many(
    scenarios: Iterable[Scenario],
    *,
    threads: int | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    t_eval: npt.ArrayLike | None = None,
) -> list[Result | BaseException]: ...
