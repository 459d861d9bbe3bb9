"""The controller families a scenario's ``controller.type`` names, found as plug-ins.

A family (:class:`~hybridnav.control.family.ControllerFamily`) bundles what the runner,
the scenario loader, ``hybridnav check`` and the figures need of one controller, and is
declared once at the bottom of its own module (``hybridnav.control.convex2d:FAMILY``, …).
Nothing else dispatches on the type name.

Families are found through the entry-point group ``hybridnav.controllers``
(INTERFACE.md): each entry point's name is a ``controller.type`` and its object a
:class:`ControllerFamily` or a function without arguments returning one.  hybridnav's own
families are declared in that group too (pyproject.toml), so every run goes through the
mechanism a plug-in uses; a package adds a controller by declaring

    [project.entry-points."hybridnav.controllers"]
    my_controller = "my_package.my_module:family"

A source tree run without being installed has no entry points; the built-in families are
then taken from :data:`BUILT_IN` directly.
"""

from __future__ import annotations

import functools
import importlib
import types
from collections.abc import Mapping
from importlib.metadata import EntryPoint, entry_points
from typing import Any

from hybridnav.control.family import ControllerFamily
from hybridnav.errors import HybridnavError

__all__ = [
    "BUILT_IN",
    "ENTRY_POINT_GROUP",
    "ControllerFamily",
    "PluginError",
    "family",
    "family_names",
    "found_through_entry_points",
]


ENTRY_POINT_GROUP = "hybridnav.controllers"
"""The entry-point group where controller families are found (INTERFACE.md)."""

_BASELINES = "hybridnav.control.baselines.families"

BUILT_IN: Mapping[str, str] = types.MappingProxyType(
    {
        "hybrid_convex_2d": "hybridnav.control.convex2d:FAMILY",
        "hybrid_nonconvex_2d": "hybridnav.control.nonconvex2d:FAMILY",
        "hybrid_convex_3d": "hybridnav.control.convex3d:FAMILY",
        "hybrid_sphere_3d": "hybridnav.control.convex3d:SPHERE_FAMILY",
        "apf": f"{_BASELINES}:APF_FAMILY",
        "navigation_function": f"{_BASELINES}:NAVIGATION_FUNCTION_FAMILY",
        "separating_hyperplane": f"{_BASELINES}:SEPARATING_HYPERPLANE_FAMILY",
    }
)
"""hybridnav's own families, ``"module:attribute"`` as pyproject.toml declares them in
:data:`ENTRY_POINT_GROUP` (a test holds the two together)."""


def load_reference(ref: str) -> Any:
    """The object an entry-point style ``"module:attribute"`` names."""
    module, _, attr = ref.partition(":")
    obj: Any = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


class PluginError(HybridnavError):
    """A controller plug-in that does not provide a valid family."""


@functools.cache
def _entry_points() -> Mapping[str, EntryPoint]:
    """The group's entry points by name (the built-ins' table where none is installed)."""
    found: dict[str, EntryPoint] = {}
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(ep.name, ep)
    return types.MappingProxyType(found)


def family_names() -> frozenset[str]:
    """The controller types this installation can run: built in and plugged in."""
    names = set(_entry_points())
    if not names & set(BUILT_IN):  # a source tree that is not installed
        names |= set(BUILT_IN)
    return frozenset(names)


def found_through_entry_points() -> frozenset[str]:
    """The types whose family comes from an installed entry point."""
    return frozenset(_entry_points())


def _checked(name: str, obj: Any, where: str) -> ControllerFamily:
    fam = obj() if callable(obj) and not isinstance(obj, ControllerFamily) else obj
    if not isinstance(fam, ControllerFamily):
        raise PluginError(
            f"controller plug-in {name!r} ({where}) gives a {type(fam).__name__}, not a "
            "hybridnav.control.registry.ControllerFamily"
        )
    if fam.name != name:
        raise PluginError(
            f"controller plug-in {name!r} ({where}) declares a family named {fam.name!r}; "
            "the entry point's name and the family's must be the same"
        )
    if fam.dimension not in (2, 3):
        raise PluginError(f"controller plug-in {name!r}: dimension must be 2 or 3")
    if "safety_margin" not in {k.name for k in fam.keys}:
        raise PluginError(
            f"controller plug-in {name!r} ({where}) declares no safety_margin key: every "
            "family declares its keys, rs among them (hybridnav.control.keys)"
        )
    return fam


@functools.cache
def family(name: str) -> ControllerFamily:
    """The family of a controller type; KeyError for a type this installation cannot run."""
    eps = _entry_points()
    if name in eps:
        ep = eps[name]
        try:
            obj = ep.load()
        except Exception as e:  # a broken plug-in names itself
            raise PluginError(
                f"controller plug-in {name!r} ({ep.value}) could not be loaded: {e}"
            ) from e
        return _checked(name, obj, ep.value)
    if name in BUILT_IN and not set(eps) & set(BUILT_IN):
        return _checked(name, load_reference(BUILT_IN[name]), BUILT_IN[name])
    raise KeyError(name)
