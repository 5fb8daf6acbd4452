"""Type stub of the compiled extension module ``auv._auv``."""

__version__: str
