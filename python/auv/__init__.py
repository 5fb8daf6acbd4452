"""auv: modeling, control design and simulation of autonomous underwater vehicles.

The numerical core is the Rust crate ``auv-core``; this package is its Python front. The
compiled module ``auv._auv`` is private: use the names re-exported here.

Submodules
----------
transforms
    Chained form (eq. 3.23), its input map (eq. 3.25) and the power form (eq. 4.37).
errors
    The exception tree rooted at :class:`AuvError`.
ivp
    :func:`integrate`: scipy's RK45 in Rust, on a Python right-hand side.

Examples
--------
>>> import numpy as np
>>> import auv
>>> auv.transforms.to_chained(np.zeros((3, 6))).shape
(3, 6)
"""

from auv import errors, ivp, transforms
from auv._auv import __version__
from auv.errors import (
    SINGULARITY_KINDS,
    SINGULARITY_TOL,
    AuvError,
    DomainError,
    IntegrationError,
    ScenarioError,
    SingularityError,
)
from auv.ivp import OdeResult, OdeSolution, integrate

__all__ = [
    "SINGULARITY_KINDS",
    "SINGULARITY_TOL",
    "AuvError",
    "DomainError",
    "IntegrationError",
    "OdeResult",
    "OdeSolution",
    "ScenarioError",
    "SingularityError",
    "__version__",
    "errors",
    "integrate",
    "ivp",
    "transforms",
]
