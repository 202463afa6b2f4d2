"""The version of symgen, written in every generated banner."""

__version__ = "0.1.0"
