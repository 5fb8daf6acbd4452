"""auv: modeling, control design and simulation of autonomous underwater vehicles.

The numerical core is the Rust crate ``auv-core``; this package is its Python front.
"""

from auv._auv import __version__

__all__ = ["__version__"]
