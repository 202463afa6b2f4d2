"""YAML loading that keeps line/column positions and rejects duplicate keys.

PyYAML's ``safe_load`` forgets where values came from and silently keeps the last of two
equal keys. Robot tables are edited by hand, so errors must point at a line: we compose the
node graph ourselves and wrap every value in :class:`Located`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import yaml


@dataclass
class Located:
    """A YAML value with its 1-based position in the source file."""

    value: Any  # dict[str, Located] | list[Located] | scalar
    line: int
    col: int
    tag: str = ""
    key_line: int = 0  # where the mapping key naming this value is (0: not in a mapping)
    key_col: int = 0

    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    def is_list(self) -> bool:
        return isinstance(self.value, list)

    def plain(self) -> Any:
        """The value with positions stripped, recursively."""
        if isinstance(self.value, dict):
            return {k: v.plain() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.plain() for v in self.value]
        return self.value


class YamlSyntaxError(Exception):
    def __init__(self, line: int, col: int, message: str):
        self.line, self.col, self.message = line, col, message
        super().__init__(message)


class DuplicateKeyError(Exception):
    def __init__(self, key: str, line: int, col: int, first_line: int):
        self.key, self.line, self.col, self.first_line = key, line, col, first_line
        super().__init__(key)


class _Loader(yaml.SafeLoader):
    """YAML 1.1's float pattern wants a dot (``5.0e-2``): ``5e-2`` and ``1e-3`` would be
    strings while ``d: 3e-1`` went through the expression parser, so one table accepted a
    literal that the next field refused. Every float literal a user writes (``5e-2``,
    ``.5``, ``1E3``, ``-2.``, ``1e400``) is a float here, as in YAML 1.2."""


_Loader.yaml_implicit_resolvers = {k: list(v) for k, v in
                                   yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:(?:[0-9][0-9_]*\.[0-9_]*|\.[0-9_]+)(?:[eE][-+]?[0-9]+)?"
               r"|[0-9][0-9_]*[eE][-+]?[0-9]+)$"),
    list("-+0123456789."))


def _convert(node: yaml.Node, loader: yaml.SafeLoader) -> Located:
    line, col = node.start_mark.line + 1, node.start_mark.column + 1
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Located] = {}
        keys: dict[str, int] = {}
        for knode, vnode in node.value:
            key = loader.construct_object(knode, deep=True)
            if not isinstance(key, str):
                key = str(key)
            if key in keys:
                raise DuplicateKeyError(
                    key, knode.start_mark.line + 1, knode.start_mark.column + 1, keys[key]
                )
            keys[key] = knode.start_mark.line + 1
            val = _convert(vnode, loader)
            # remember where the key itself is, for "unknown key" messages
            val.key_line, val.key_col = knode.start_mark.line + 1, knode.start_mark.column + 1
            out[key] = val
        return Located(out, line, col, node.tag)
    if isinstance(node, yaml.SequenceNode):
        return Located([_convert(v, loader) for v in node.value], line, col, node.tag)
    return Located(loader.construct_object(node, deep=True), line, col, node.tag)


def load_located(text: str) -> Located:
    """Parse one YAML document into :class:`Located` values."""
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return Located(None, 1, 1)
        return _convert(node, loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        message = exc.problem or str(exc)
        rows = text.splitlines()
        at = rows[line - 1][col - 1:col] if line <= len(rows) else ""
        if at == "\t" or "tab character" in message:  # PyYAML's words name no remedy
            message = "tab character: indent with spaces (YAML takes no tab here)"
        raise YamlSyntaxError(line, col, message) from None
    finally:
        loader.dispose()
