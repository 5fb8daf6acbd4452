"""Type stub of the compiled extension module ``auv._auv`` (private; use ``auv``).

Mirrors every name exported by ``crates/auv-py/src/lib.rs``.
"""

from collections.abc import Sequence
from typing import Callable, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "AuvError",
    "DomainError",
    "IntegrationError",
    "OdeResult",
    "OdeSolution",
    "SINGULARITY_KINDS",
    "SINGULARITY_TOL",
    "ScenarioError",
    "SingularityError",
    "__version__",
    "body_inputs",
    "chained_inputs",
    "from_chained",
    "from_power",
    "integrate",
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

def to_chained(q: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def from_chained(x: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def chained_inputs(q: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def body_inputs(q: npt.ArrayLike, u: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def to_power(x: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def from_power(p: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

@final
class OdeSolution:
    @property
    def t_min(self) -> float: ...
    @property
    def t_max(self) -> float: ...
    @property
    def ts(self) -> npt.NDArray[np.float64]: ...
    def __call__(self, t: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

@final
class OdeResult:
    @property
    def t(self) -> npt.NDArray[np.float64]: ...
    @property
    def y(self) -> npt.NDArray[np.float64]: ...
    @property
    def nfev(self) -> int: ...
    @property
    def naccept(self) -> int: ...
    @property
    def nreject(self) -> int: ...
    @property
    def njev(self) -> int: ...
    @property
    def nlu(self) -> int: ...
    @property
    def status(self) -> int: ...
    @property
    def message(self) -> str: ...
    @property
    def success(self) -> bool: ...
    @property
    def t_events(self) -> list[npt.NDArray[np.float64]]: ...
    @property
    def y_events(self) -> list[npt.NDArray[np.float64]]: ...
    @property
    def sol(self) -> OdeSolution | None: ...

def integrate(
    fun: Callable[[float, npt.NDArray[np.float64]], npt.ArrayLike],
    t_span: npt.ArrayLike,
    y0: npt.ArrayLike,
    *,
    rtol: float = 1e-3,
    atol: float | npt.ArrayLike | None = None,
    t_eval: npt.ArrayLike | None = None,
    max_step: float = ...,
    first_step: float | None = None,
    events: Callable[..., float] | Sequence[Callable[..., float]] | None = None,
    dense_output: bool = False,
) -> OdeResult: ...
