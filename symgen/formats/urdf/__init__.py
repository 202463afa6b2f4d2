"""URDF <-> Khalil-Kleinfinger tables: reading the file (``read``), a serial chain
(``chain``) or a tree (``tree``) imported as a table, and a table exported (``write``)."""

from . import chain as _chain
from .read import URDFError, as_read, parse
from .tree import import_tree
from .write import export


def import_chain(path, base: str | None = None, tip: str | None = None,
                 name: str | None = None, gravity=None, literal_angles: bool = False,
                 strict: bool = False) -> tuple[dict, list[str]]:
    """The chain from ``base`` to ``tip`` as a table (:func:`chain.chain_table`), or the
    tree it becomes when mimic joints of the chain carry links off it."""
    try:
        return _chain.chain_table(path, base, tip, name, gravity, literal_angles, strict)
    except _chain.Branches as b:
        table, warnings = import_tree(path, b.base, b.tips, name, gravity, literal_angles,
                                      strict=strict)
        return table, [b.note, *warnings]


__all__ = ["import_chain", "import_tree", "export", "as_read", "parse", "URDFError"]
