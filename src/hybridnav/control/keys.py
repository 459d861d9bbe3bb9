"""The keys of a controller family, declared once.

Each family module lists its scenario keys (``controller.<key>``) as :class:`Key` values
in ``KEYS``: the name, the thesis's symbol and equation, the value's kind and unit, the
default rule and the admissible range in words, and a one-line meaning.  Everything
else is generated from that list: the loader's key model and the JSON schema
(``hybridnav schema``), the unknown-key check of ``params_for_start``, the magnitude
rules by unit, ``hybridnav info`` and the key tables of docs/scenario-format.md (a test
holds the tables to the declarations).  The rules between keys and the world (γ < r̄s −
rs, …) stay in the family's ``params_for_start``, which derives every value.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

KeyKind = Literal["positive", "nonnegative", "count", "flag", "vector", "choice", "disk"]
"""What a key's value is: a number > 0, a number ≥ 0, an integer ≥ 1, true/false, a
vector of the scenario's dimension, one of ``choices``, or a disk ``{center, radius}``
given in the file's frame (moved to the target frame with the world)."""

Unit = Literal["m", "1/s", "s", ""]
"""A key's unit: lengths (the magnitude rules scale them with the world), gains of a
velocity law u = −κx (κ·dt ≤ 1), times, or none."""


@dataclass(frozen=True)
class Key:
    """One ``controller.<name>`` key of a family."""

    name: str
    symbol: str
    """The thesis's (or SPEC's) name and equation, e.g. ``γs (3.9)``."""
    kind: KeyKind
    default: str
    """The default rule in words (``"γ/2"``, ``"0.2"``, ``"one integration step"``)."""
    rule: str
    """The admissible range or rule in words (``"0 < γs < γ"``)."""
    meaning: str = ""
    """One line: what the key does, where the symbol alone does not say it."""
    unit: Unit = ""
    choices: tuple[Any, ...] = ()
    """The values of a ``choice`` key."""

    def __post_init__(self) -> None:
        if (self.kind == "choice") != bool(self.choices):
            raise ValueError(f"key {self.name}: choices go with kind 'choice' only")


SAFETY_MARGIN = "safety_margin"
"""The key every family takes besides its own (rs; ``controller.safety_margin``)."""


def key_names(keys: Iterable[Key]) -> frozenset[str]:
    """The names of ``keys``."""
    return frozenset(k.name for k in keys)


def keys_with_unit(keys: Iterable[Key], unit: Unit) -> frozenset[str]:
    """The names of the keys of ``unit``."""
    return frozenset(k.name for k in keys if k.unit == unit)


def check_unique(family: str, keys: Sequence[Key]) -> tuple[Key, ...]:
    """``keys`` as a tuple, refusing a name declared twice (a family's own error)."""
    seen: set[str] = set()
    for k in keys:
        if k.name in seen:
            raise ValueError(f"{family}: key {k.name!r} declared twice")
        seen.add(k.name)
    return tuple(keys)


def markdown_table(keys: Sequence[Key]) -> str:
    """The key table of docs/scenario-format.md for one family."""
    lines = ["| key | thesis | meaning | default | rule |", "|---|---|---|---|---|"]
    for k in keys:
        lines.append(f"| `{k.name}` | {k.symbol} | {k.meaning} | {k.default} | {k.rule} |")
    return "\n".join(lines)


def info_row(k: Key) -> dict[str, Any]:
    """What ``hybridnav info CONTROLLER --json`` says of one key."""
    row: dict[str, Any] = {
        "key": k.name,
        "thesis": k.symbol,
        "type": k.kind,
        "unit": k.unit,
        "default": k.default,
        "rule": k.rule,
        "meaning": k.meaning,
    }
    if k.choices:
        row["choices"] = list(k.choices)
    return row


UNICYCLE_LAYERS = (
    "; with `model: unicycle`, where that fails the unicycle's layer rule: the first γ, γs "
    "of the loader's grid that passes (docs/scenario-format.md)"
)
"""Added to the default rule of γ and γs of the families a unicycle drives
(:func:`hybridnav.scenario.load.unicycle_layers`)."""
