"""SDF -> Khalil-Kleinfinger tables: reading the file (``read``), its spanning tree and the
joints that close its loops (``tree``), the import (``importer``)."""

from .importer import import_sdf
from .read import SDFError, as_read, parse

__all__ = ["import_sdf", "as_read", "parse", "SDFError"]
