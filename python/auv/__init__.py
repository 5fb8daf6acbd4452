"""auv: modeling, control design and simulation of autonomous underwater vehicles.

The numerical core is the Rust crate ``auv-core``; this package is its Python front. The
compiled module ``auv._auv`` is private: use the names re-exported here.

Submodules
----------
transforms
    Chained form (eq. 3.23), its input map (eq. 3.25) and the power form (eq. 4.37).
analysis
    Lie brackets, the rank condition (eq. 3.15), linearization (eqs. 3.17-3.18), Kalman rank
    and the controllability Gramian.
errors
    The exception tree rooted at :class:`AuvError`.
ivp
    :func:`integrate`: scipy's RK45 in Rust, on a Python right-hand side.
simulation
    :class:`Scenario`, :func:`simulate`, :func:`simulate_many`, :func:`monte_carlo`: closed
    loops of chapters 4-6.
reference
    Reference trajectories of §4.2 (eqs. 4.1-4.7), including a Python-callable one.
controllers
    The controllers of §4.3-§4.5.
guidance
    Paths through waypoints, helices and surveys, and the line-of-sight laws.
control
    The flat outputs of §4.2 as a python-control ``FlatSystem``: plan with ``flatsys``,
    track with :func:`simulate` (python-control is imported by the first call).
plot
    The book's figures (matplotlib is imported by the first plot, not by ``import auv``).

Examples
--------
>>> import numpy as np
>>> import auv
>>> auv.transforms.to_chained(np.zeros((3, 6))).shape
(3, 6)
"""

from auv import (
    analysis,
    control,
    controllers,
    errors,
    guidance,
    ivp,
    plot,
    reference,
    simulation,
    transforms,
)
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
from auv.simulation import (
    MonteCarloResult,
    Result,
    Scenario,
    make_scenario,
    monte_carlo,
    scenarios,
    simulate,
    simulate_many,
)

__all__ = [
    "SINGULARITY_KINDS",
    "SINGULARITY_TOL",
    "AuvError",
    "DomainError",
    "IntegrationError",
    "MonteCarloResult",
    "OdeResult",
    "OdeSolution",
    "Result",
    "Scenario",
    "ScenarioError",
    "SingularityError",
    "__version__",
    "analysis",
    "control",
    "controllers",
    "errors",
    "guidance",
    "integrate",
    "ivp",
    "make_scenario",
    "monte_carlo",
    "plot",
    "reference",
    "scenarios",
    "simulate",
    "simulate_many",
    "simulation",
    "transforms",
]
