"""The JSON Schema (draft 2020-12) of the scenario file, generated from the loader's models.

``hybridnav schema`` prints it (INTERFACE.md).  It is derived, not written: the document's
keys come from :class:`~hybridnav.scenario.ScenarioFile` and its parts, and the
``controller`` mapping is one alternative per controller type, each with the keys of that
type's key model (:func:`~hybridnav.scenario.controller_key_model`, generated from the
family's declared keys).  A shape item
(``obstacles[i]``, ``workspace``) holds exactly one shape key.

The schema says what a file may contain key by key; the loader's rules between keys (the
dimension of every vector, a start in the free space, the controller's admissible ranges
derived from the world) are checked by ``hybridnav check``, which no schema can express.
"""

from __future__ import annotations

import copy
from typing import Any

from hybridnav.scenario import (
    ControllerModel,
    ScenarioFile,
    controller_key_model,
    controller_types,
)

DRAFT = "https://json-schema.org/draft/2020-12/schema"

_SHAPE_MODELS = ("ObstacleModel", "WorkspaceModel")


def _without_null(prop: dict[str, Any]) -> dict[str, Any]:
    """``X | None`` -> ``X`` (a shape key given must hold a shape)."""
    alts = [a for a in prop.get("anyOf", []) if a != {"type": "null"}]
    if len(alts) != 1:
        return prop
    out = {k: v for k, v in prop.items() if k not in ("anyOf", "default")}
    return {**alts[0], **out}


def _controller_alternative(ctype: str, defs: dict[str, Any]) -> dict[str, Any]:
    """The ``controller`` mapping of one type: ``type`` fixed, its own keys, nothing else."""
    keys = controller_key_model(ctype).model_json_schema(ref_template="#/$defs/{model}")
    defs.update(keys.pop("$defs", {}))
    common = ControllerModel.model_json_schema()["properties"]
    props = {
        "type": {"const": ctype},
        "safety_margin": common["safety_margin"],
        **keys.get("properties", {}),
    }
    return {
        "title": f"controller of type {ctype}",
        "type": "object",
        "properties": props,
        "required": ["type"],
        "additionalProperties": False,
    }


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema of a scenario file (draft 2020-12)."""
    doc = copy.deepcopy(ScenarioFile.model_json_schema(ref_template="#/$defs/{model}"))
    defs: dict[str, Any] = doc.setdefault("$defs", {})
    for name in _SHAPE_MODELS:
        shape = defs[name]
        shape["properties"] = {k: _without_null(v) for k, v in shape["properties"].items()}
        shape["minProperties"] = 1
        shape["maxProperties"] = 1
    alternatives = [_controller_alternative(t, defs) for t in sorted(controller_types())]
    defs["ControllerModel"] = {
        "title": "controller",
        "description": ControllerModel.__doc__ or "",
        "type": "object",
        "required": ["type"],
        "properties": {"type": {"enum": sorted(controller_types())}},
        "oneOf": alternatives,
    }
    return {
        "$schema": DRAFT,

        "title": "hybridnav scenario file",
        "description": "A scenario of hybridnav (docs/scenario-format.md): the world, the "
        "robot, the controller, the sensing and the simulation.",
        **{k: v for k, v in doc.items() if k not in ("title", "description")},
    }
