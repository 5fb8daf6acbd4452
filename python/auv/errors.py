"""Exceptions raised by :mod:`auv`.

All of them derive from :class:`AuvError`, so ``except auv.AuvError`` catches every failure of
the model or the numerics. Bad arguments raise the built-ins instead: a wrong shape or a
non-finite value raises :class:`ValueError`, a non-numeric argument :class:`TypeError`.

::

    Exception
    └── AuvError
        ├── SingularityError   .kind .quantity .value .time .state .index
        ├── DomainError        .map .condition .quantity .value .index   (also a ValueError)
        ├── IntegrationError   .time
        └── ScenarioError      .path .line .key .message

Attributes
----------
The attributes are set on every instance that :mod:`auv` raises:

``SingularityError``
    ``kind`` (str, one of :data:`SINGULARITY_KINDS`, e.g. ``"pitch_gimbal_lock"``),
    ``quantity`` (str, the vanishing quantity, e.g. ``"cos θ"``), ``value`` (float, its value,
    below :data:`SINGULARITY_TOL` in magnitude), ``time`` (float or None, the time when known),
    ``state`` (numpy.ndarray, the state at which it happened), ``index`` (int or None, the
    failing row of a batch).
``DomainError``
    ``map`` (str, e.g. ``"chained form (3.23)"``), ``condition`` (str, the violated condition,
    e.g. ``"|ψ| < π/2 (cos ψ > 0)"``), ``quantity`` (str), ``value`` (float), ``index``.
``IntegrationError``
    ``time`` (float, the time reached); when the right-hand side failed, or the sample at an
    output time (the message then begins ``the sample at t = ...``), ``__cause__`` is the
    exception it raised.
``ScenarioError``
    ``path`` (str or None, the scenario file), ``line`` (int or None), ``key`` (str or None, the
    dotted key such as ``"controller.poles"``), ``message`` (str).

Examples
--------
>>> import numpy as np
>>> import auv
>>> try:
...     auv.transforms.to_chained([[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, np.pi / 2, 0]])
... except auv.SingularityError as e:
...     print(e.kind, e.index)
pitch_gimbal_lock 1
"""

from auv._auv import (
    SINGULARITY_KINDS,
    SINGULARITY_TOL,
    AuvError,
    DomainError,
    IntegrationError,
    ScenarioError,
    SingularityError,
)

__all__ = [
    "SINGULARITY_KINDS",
    "SINGULARITY_TOL",
    "AuvError",
    "DomainError",
    "IntegrationError",
    "ScenarioError",
    "SingularityError",
]
