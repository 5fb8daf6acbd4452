"""Type stub of the compiled extension module ``auv._auv`` (private; use ``auv``).

Mirrors every name exported by ``crates/auv-py/src/lib.rs``.
"""

import numpy as np
import numpy.typing as npt

__all__ = [
    "AuvError",
    "DomainError",
    "IntegrationError",
    "SINGULARITY_KINDS",
    "SINGULARITY_TOL",
    "ScenarioError",
    "SingularityError",
    "__version__",
    "body_inputs",
    "chained_inputs",
    "from_chained",
    "from_power",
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
