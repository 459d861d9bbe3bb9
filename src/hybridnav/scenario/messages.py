"""Messages: pydantic's errors and the loader's rules as one-line errors naming a key.

Every refusal of a scenario (or campaign) file is a :class:`~hybridnav.errors.ScenarioError`
``file: key: rule (line N)``: the dotted key (:func:`dotted`, ``obstacles[2].disk.radius``),
a rule in words (:func:`schema_error` for the schema's errors, :class:`Checker` for the
loader's own rules), and the key's line in the file (:func:`~.yaml_io.line_of`).
"""

from __future__ import annotations

import difflib
import re
import types
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Union, get_args, get_origin

import yaml
from pydantic import BaseModel, ValidationError

from hybridnav.errors import ScenarioError
from hybridnav.scenario.model import OneOf
from hybridnav.scenario.yaml_io import TOP_KEY, line_of

__all__ = [
    "Checker",
    "describe",
    "dotted",
    "key_loc",
    "ordered_errors",
    "schema_error",
    "unknown_key_rule",
]

_SEXAGESIMAL = re.compile(r"[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?")


def dotted(loc: Sequence[str | int]) -> str:
    """``("obstacles", 2, "disk", "radius")`` -> ``"obstacles[2].disk.radius"``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or TOP_KEY


def key_loc(key: str) -> tuple[str | int, ...]:
    """``"obstacles[2].disk"`` -> ``("obstacles", 2, "disk")`` (inverse of :func:`dotted`)."""
    out: list[str | int] = []
    for name, index in re.findall(r"([A-Za-z_][A-Za-z_0-9]*)|\[(\d+)\]", key):
        out.append(name if name else int(index))
    return tuple(out)


def _unwrap(tp: Any) -> Any:
    """Strip Annotated and Optional from an annotation."""
    while True:
        origin = get_origin(tp)
        if origin is Annotated:
            tp = get_args(tp)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in get_args(tp) if a is not type(None)]
            if len(args) != 1:
                return tp
            tp = args[0]
        else:
            return tp


def _model_at(root: type[BaseModel], loc: Sequence[str | int]) -> type[BaseModel] | None:
    """The schema model that validates the mapping at ``loc`` (None if not a model)."""
    tp: Any = root
    for part in loc:
        tp = _unwrap(tp)
        if isinstance(part, int):
            if get_origin(tp) is not list:
                return None
            tp = get_args(tp)[0]
        else:
            if not (isinstance(tp, type) and issubclass(tp, BaseModel)):
                return None
            f = tp.model_fields.get(part)
            if f is None:
                return None
            tp = f.annotation
    tp = _unwrap(tp)
    return tp if isinstance(tp, type) and issubclass(tp, BaseModel) else None


def describe(value: Any) -> str:
    """A short description of a YAML value for messages."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, int) and len(str(abs(value))) > 30:
        return f"an integer of {len(str(abs(value)))} digits"
    if isinstance(value, (int, float)):
        return repr(value)
    return f"a {type(value).__name__}"


def _sexagesimal_hint(text: str) -> str:
    """For ``1:30``: YAML 1.1's base-60 reading (90), which this loader does not make."""
    if not _SEXAGESIMAL.fullmatch(text.strip()):
        return ""
    return (
        " (base-60 numbers such as 1:30 are not read as numbers: write the value in "
        "plain decimal, e.g. 90 for 1:30)"
    )


def unknown_key_rule(key: str, allowed: Sequence[str], what: str, where: str = "") -> str:
    near = difflib.get_close_matches(key, allowed, n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    return f"unknown {what} {key!r}{where}{hint} (expected one of: {', '.join(allowed)})"


def _num(v: Any) -> str:
    """A bound for a message: 0.0 -> 0."""
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return repr(v)


def _rule(err: Mapping[str, Any], root: type[BaseModel], loc: Sequence[str | int]) -> str:
    """A readable rule for one pydantic error."""
    kind = err["type"]
    ctx = err.get("ctx") or {}
    value = err.get("input")
    if kind == "missing":
        return "required key is missing"
    if kind == "extra_forbidden":
        parent = _model_at(root, loc[:-1])
        allowed = list(parent.model_fields) if parent is not None else []
        what = "shape key" if parent is not None and issubclass(parent, OneOf) else "key"
        return unknown_key_rule(str(loc[-1]), allowed, what)
    if kind in ("float_type", "float_parsing", "int_type") and isinstance(value, str):
        sexagesimal = _sexagesimal_hint(value)
        if sexagesimal:
            return f"must be a number, got {describe(value)}{sexagesimal}"
    if kind in ("float_type", "float_parsing"):
        if isinstance(value, int) and not isinstance(value, bool):  # beyond the float range
            return f"must be at most 10⁶ in magnitude, got {describe(value)}"
        return f"must be a number, got {describe(value)}"
    if kind in ("int_type", "int_parsing", "int_from_float"):
        return f"must be an integer, got {describe(value)}"
    if kind == "string_type":
        return f"must be a string, got {describe(value)}"
    if kind == "finite_number":
        return f"must be a finite number, got {value!r}"
    if kind == "greater_than":
        return f"must be greater than {_num(ctx.get('gt'))}, got {describe(value)}"
    if kind == "less_than":
        return f"must be less than {_num(ctx.get('lt'))}, got {describe(value)}"
    if kind == "greater_than_equal":
        return f"must be at least {_num(ctx.get('ge'))}, got {describe(value)}"
    if kind == "too_short":
        n = ctx.get("min_length")
        if loc and loc[-1] == "name":
            return "must not be empty"
        return f"must have at least {n} items, got {ctx.get('actual_length')}"
    if kind == "string_too_short":
        return "must not be empty"
    if kind == "too_long":
        return f"must have at most {ctx.get('max_length')} items"
    if kind == "list_type":
        return f"must be a list, got {describe(value)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return f"must be a mapping (key: value), got {describe(value)}"
    if kind == "literal_error":
        return f"must be {ctx.get('expected')}, got {describe(value)}"
    if kind == "value_error":
        return str(ctx.get("error", err.get("msg", "invalid value")))
    return str(err.get("msg", "invalid value"))


def ordered_errors(e: ValidationError) -> list[Any]:
    """The errors of ``e``, unknown keys first (in the file's order), then the others.

    A misspelt key (``raduis:``) also makes the key it was meant to be missing; the
    unknown key is the cause, so it is named first.
    """
    errs = list(e.errors())
    return sorted(errs, key=lambda err: err["type"] != "extra_forbidden")


def _misspelt_key(
    err: Mapping[str, Any], root: type[BaseModel], loc: Sequence[str | int]
) -> tuple[str, str] | None:
    """For a missing key whose mapping holds a key of a similar name that the schema
    does not declare (e.g. ``controller: {tpye: ...}``, where the controller's own keys
    are allowed): that key and the rule naming it, else None."""
    given = err.get("input")
    parent = _model_at(root, loc[:-1])
    if not isinstance(given, Mapping) or parent is None or not loc:
        return None
    missing = str(loc[-1])
    strangers = [str(k) for k in given if str(k) not in parent.model_fields]
    near = difflib.get_close_matches(missing, strangers, n=1)
    if not near:
        return None
    return near[0], (
        f"unknown key {near[0]!r}; did you mean {missing!r}? (the required key {missing!r} "
        "is missing)"
    )


def schema_error(
    e: ValidationError,
    root: type[BaseModel],
    file: str,
    node: yaml.Node | None,
    prefix: tuple[str | int, ...] = (),
) -> ScenarioError:
    """The first error of a ValidationError as a ScenarioError: an unknown key before
    any other (:func:`ordered_errors`), and a missing key whose mapping holds a key of
    a similar name is reported as that key misspelt."""
    errs = ordered_errors(e)
    err = errs[0]
    loc = tuple(err["loc"])
    rule = _rule(err, root, loc)
    meant: tuple[str | int, ...] | None = None  # the missing key a misspelling explains
    if err["type"] == "missing":
        misspelt = _misspelt_key(err, root, loc)
        if misspelt is not None:
            meant, loc, rule = loc, (*loc[:-1], misspelt[0]), misspelt[1]
    elif err["type"] == "extra_forbidden":
        parent = _model_at(root, loc[:-1])
        fields = list(parent.model_fields) if parent is not None else []
        near = difflib.get_close_matches(str(loc[-1]), fields, n=1)
        meant = (*loc[:-1], near[0]) if near else None
    more = [
        x for x in errs[1:] if not (x["type"] == "missing" and tuple(x["loc"]) == meant)
    ]
    if more:
        rule += f" (and {len(more)} more problem{'s' if len(more) > 1 else ''})"
    full = prefix + loc
    return ScenarioError(file, dotted(full), rule, line=line_of(node, full))


class Checker:
    """Raises errors that point at a key of one file: ScenarioErrors, or those of the
    ``error`` class given (a campaign file's CampaignError)."""

    def __init__(
        self, file: str, node: yaml.Node | None, error: type[ScenarioError] = ScenarioError
    ) -> None:
        self.file = file
        self.node = node
        self.error_type = error

    def error(self, loc: tuple[str | int, ...], rule: str) -> ScenarioError:
        return self.error_type(self.file, dotted(loc), rule, line=line_of(self.node, loc))
