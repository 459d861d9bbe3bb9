"""Reading a scenario (or campaign) file's YAML: strict, bounded, with line numbers.

Stage 1 of the loader (:mod:`hybridnav.scenario`): YAML syntax (with line and column)
and duplicate keys, read as YAML 1.2 reads numbers (``1e-3`` is a number, ``1:30`` is
not), the file's size, nesting depth and number of values bounded
(:data:`MAX_FILE_CHARS`, :data:`MAX_DEPTH`, :data:`MAX_NODES`).  :func:`read_yaml`
returns the data and its node tree; :func:`line_of` finds the line of a key in it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

import yaml

from hybridnav.errors import ScenarioError

__all__ = [
    "FILE_KEY",
    "MAX_DEPTH",
    "MAX_FILE_CHARS",
    "MAX_NODES",
    "TOP_KEY",
    "line_of",
    "read_yaml",
]

FILE_KEY = "file"
"""The key of errors about the file as a whole (missing, unreadable)."""
TOP_KEY = "(top level)"
"""The key of errors about the document as a whole (empty, not a mapping)."""

MAX_FILE_CHARS = 1_000_000
"""A scenario file is at most this many characters (1 MB)."""

MAX_DEPTH = 64
"""Mappings and lists nest at most this deep (a scenario needs 5 levels)."""

MAX_NODES = 100_000
"""The document holds at most this many values (numbers, strings, lists, mappings),
every alias expanded (``&a``/``*a`` repeat a value without copying it: a few lines can
stand for 10⁹ values).  100,000 values load in about a second."""

_INT_12 = re.compile(r"(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)\Z")
_FLOAT_12 = re.compile(
    r"(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))\Z"
)
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_MAX_DIGITS = 400
"""An integer literal longer than this is refused (a float overflows at 309 digits)."""


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses a key given twice in one mapping, nesting deeper than
    :data:`MAX_DEPTH`, and reads numbers as YAML 1.2 does.

    PyYAML resolves numbers by YAML 1.1: ``1e-3`` (no dot) is a string there, ``1:30`` is
    the base-60 number 90, ``017`` is octal 15 and ``1_000`` is 1000.  Here a plain
    scalar is an integer when it matches ``[-+]?[0-9]+`` (decimal), ``0o17`` or ``0x1F``,
    and a float when it matches the YAML 1.2 core schema (``1e-3``, ``1E-3``, ``.5``,
    ``5.``, ``-2.5e+3``, ``.inf``, ``.nan``); anything else — ``1:30``, ``1_000`` — stays a
    string and the schema refuses it where a number belongs.
    """

    yaml_implicit_resolvers = {  # noqa: RUF012 - PyYAML's class attribute, replaced
        first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None,
                    None,
                    f"mappings and lists nest more than {MAX_DEPTH} levels deep "
                    "(a scenario needs 5)",
                    event.start_mark,
                )
            node: yaml.Node | None = super().compose_node(parent, index)
            return node
        finally:
            self._depth -= 1

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":  # <<: *defaults (merged below)
                continue
            if not isinstance(key_node, yaml.ScalarNode):
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    "a key must be a plain name, not a list or a mapping",
                    key_node.start_mark,
                )
            key = self.construct_object(key_node, deep=deep)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    f"key {key!r} given twice in one mapping (first at line {seen[key]})",
                    key_node.start_mark,
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        text = str(self.construct_scalar(node)).strip()
        digits = text.lstrip("+-")
        if len(digits) > _MAX_DIGITS:
            raise yaml.constructor.ConstructorError(
                None, None, f"an integer of {len(digits)} digits is too large", node.start_mark
            )
        try:
            if digits[:2] in ("0o", "0x"):
                sign = -1 if text.startswith("-") else 1
                return sign * int(digits[2:], 8 if digits[1] == "o" else 16)
            return int(text, 10)
        except ValueError:
            raise yaml.constructor.ConstructorError(
                None, None, f"{text!r} is not an integer", node.start_mark
            ) from None

    def construct_yaml_float(self, node: yaml.ScalarNode) -> float:
        text = str(self.construct_scalar(node)).strip()
        low = text.lower()
        if low in (".inf", "+.inf", "-.inf", ".nan"):
            value = math.nan if low == ".nan" else math.inf
            return -value if low.startswith("-") else value
        if len(text) > _MAX_DIGITS or not _FLOAT_12.fullmatch(text):
            raise yaml.constructor.ConstructorError(
                None, None, f"{text[:40]!r} is not a number", node.start_mark
            )
        return float(text)

    def construct_yaml_timestamp(self, node: yaml.ScalarNode) -> Any:
        try:
            return super().construct_yaml_timestamp(node)
        except ValueError as e:
            raise yaml.constructor.ConstructorError(
                None, None, f"{node.value!r} is not a valid date ({e})", node.start_mark
            ) from None


_StrictLoader.add_implicit_resolver(_INT_TAG, _INT_12, list("-+0123456789"))
_StrictLoader.add_implicit_resolver(_FLOAT_TAG, _FLOAT_12, list("-+.0123456789"))
_StrictLoader.add_constructor(_INT_TAG, _StrictLoader.construct_yaml_int)
_StrictLoader.add_constructor(_FLOAT_TAG, _StrictLoader.construct_yaml_float)
_StrictLoader.add_constructor("tag:yaml.org,2002:timestamp", _StrictLoader.construct_yaml_timestamp)


def _expanded_size(root: yaml.Node) -> int | None:
    """The number of values of the document with every alias expanded, counted up to
    ``MAX_NODES + 1``; None when an alias refers to a value that contains it (a cycle)."""
    size: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        children: list[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        if done:
            on_path.discard(key)
            size[key] = min(MAX_NODES + 1, 1 + sum(size[id(c)] for c in children))
            continue
        if key in size:
            continue
        if key in on_path:
            return None
        on_path.add(key)
        stack.append((node, True))
        for c in children:
            if id(c) in on_path:
                return None
            if id(c) not in size:
                stack.append((c, False))
    return size[id(root)]


_CParser: Any
try:  # libyaml's parser and composer, several times faster than PyYAML's own
    import yaml._yaml as _libyaml

    _CParser = _libyaml.CParser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    _CParser = None


if _CParser is not None:

    class _CStrictLoader(_CParser, _StrictLoader):
        """:class:`_StrictLoader` on libyaml's parser (its resolver and constructor)."""

        def __init__(self, stream: str) -> None:
            _CParser.__init__(self, stream)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
            self._depth = 0


def _prescan(text: str, file: str) -> None:
    """Nesting depth and number of values from libyaml's event stream (iterative),
    before libyaml's composer (recursive in C) builds the node tree."""
    assert _CParser is not None
    parser = _CParser(text)
    depth = events = 0
    try:
        while True:
            ev = parser.get_event()
            events += 1
            if isinstance(ev, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                depth += 1
                if depth > MAX_DEPTH:
                    mark = ev.start_mark
                    raise ScenarioError(
                        file,
                        f"line {mark.line + 1}, column {mark.column + 1}" if mark else TOP_KEY,
                        f"invalid YAML: mappings and lists nest more than {MAX_DEPTH} levels "
                        "deep (a scenario needs 5)",
                    )
            elif isinstance(ev, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                depth -= 1
            elif isinstance(ev, yaml.StreamEndEvent):
                return
            if events > 2 * MAX_NODES:  # a value is 1 event, a list or mapping 2
                raise ScenarioError(file, TOP_KEY, _too_many_values())
    finally:
        parser.dispose()


def _too_many_values() -> str:
    return (
        f"the document holds more than {MAX_NODES:,} values (numbers, strings, lists, "
        "mappings; aliases *name expanded)"
    )


def read_yaml(text: str, file: str) -> tuple[Any, yaml.Node | None]:
    """The document's data and its node tree (for line numbers)."""
    if len(text) > MAX_FILE_CHARS:
        raise ScenarioError(
            file,
            FILE_KEY,
            f"is {len(text):,} characters long; a scenario file has at most {MAX_FILE_CHARS:,}",
        )
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        line = text.count("\n", 0, e.start) + 1
        raise ScenarioError(
            file,
            f"line {line}, column {e.start - (text.rfind(chr(10), 0, e.start) + 1) + 1}",
            f"the text holds U+{ord(text[e.start]):04X}, a lone surrogate, which is not a "
            "character: a scenario file is UTF-8 text",
        ) from None
    loader: Any = None
    try:
        if _CParser is not None:
            _prescan(text, file)
            loader = _CStrictLoader(text)
        else:  # pragma: no cover - PyYAML built without libyaml
            loader = _StrictLoader(text)
        node = loader.get_single_node()
        if node is not None:
            n = _expanded_size(node)
            if n is None:
                raise ScenarioError(
                    file,
                    TOP_KEY,
                    "invalid YAML: an alias (*name) refers to a value that contains it",
                )
            if n > MAX_NODES:
                raise ScenarioError(file, TOP_KEY, _too_many_values())
        data = loader.construct_document(node) if node is not None else None
    except yaml.reader.ReaderError as e:
        position = max(0, min(int(e.position), len(text)))
        line = text.count("\n", 0, position) + 1
        column = position - (text.rfind("\n", 0, position) + 1) + 1
        char = e.character if isinstance(e.character, int) else ord(str(e.character)[:1] or "?")
        raise ScenarioError(
            file,
            f"line {line}, column {column}",
            f"the file contains the control character U+{char:04X}; a scenario file is "
            "plain text (tabs and line breaks only)",
        ) from None
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else TOP_KEY
        what = e.problem or e.context or "invalid YAML"
        if "maximum nesting depth" in what:  # libyaml's own limit (1000), met first
            what = f"mappings and lists nest more than {MAX_DEPTH} levels deep (a scenario needs 5)"
        raise ScenarioError(file, where, f"invalid YAML: {what}") from None
    except yaml.YAMLError as e:
        raise ScenarioError(file, TOP_KEY, f"invalid YAML: {e}") from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, node


def line_of(node: yaml.Node | None, loc: Sequence[str | int]) -> int | None:
    """The line (1-based) of the deepest node of ``loc`` the document has.

    None when the document lacks even the first key of ``loc`` (a missing top-level key).
    """
    if node is None:
        return None
    line: int | None = None
    cur: yaml.Node = node
    for part in loc:
        if isinstance(cur, yaml.MappingNode) and isinstance(part, str):
            for k, v in cur.value:
                if isinstance(k, yaml.ScalarNode) and k.value == part:
                    line, cur = k.start_mark.line + 1, v
                    break
            else:
                return line
        elif isinstance(cur, yaml.SequenceNode) and isinstance(part, int):
            if not 0 <= part < len(cur.value):
                return line
            cur = cur.value[part]
            line = cur.start_mark.line + 1
        else:
            return line
    return line
