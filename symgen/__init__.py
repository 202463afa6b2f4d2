"""symgen: symbolic models of serial robots in the Khalil-Kleinfinger notation."""

__version__ = "0.1.0"
