"""The controller families a scenario's ``controller.type`` names, found as plug-ins.

A family bundles what the runner, the scenario loader and ``hybridnav check`` need of one
controller: its keys (declared once, :mod:`hybridnav.control.keys`), how to derive and
check its parameters from the world for a start, what ``check`` reports, how to build the
controller, and the solver settings that suit it.  Nothing else dispatches on the type
name.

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
import types
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from importlib.metadata import EntryPoint, entry_points
from typing import Any

from hybridnav.control.keys import Key
from hybridnav.errors import HybridnavError
from hybridnav.hybrid.solver import SolverConfig


@dataclass(frozen=True)
class ControllerFamily:
    """One ``controller.type``: its parameter rules, its controller, its solver settings."""

    name: str
    dimension: int
    params_for_start: Callable[[Any, float, float | None, Mapping[str, Any], Sequence[float]], Any]
    """(world, radius, safety_margin, overrides, start) -> params; raises ParameterError."""
    check_report: Callable[
        [Any, float, float | None, Mapping[str, Any], Sequence[Sequence[float]]], dict[str, Any]
    ]
    """(world, radius, safety_margin, overrides, starts) -> what `hybridnav check` prints."""
    make_controller: Callable[[Any], Any]
    """params -> a controller (flow, in_flow_set, in_jump_set, jump, mode, initial_state)."""
    solver_config: Callable[[Any, float, float], SolverConfig]
    """(params, t_max, dt) -> solver settings."""
    sampled_data_check: Callable[[Any, Any, Sequence[Sequence[float]], float, float | None], None]
    """(params, world, starts, control_rate, max_speed) -> None; raises ParameterError
    when the control period is too long for the layers (SPEC §5)."""
    sensing_defaults: Callable[[str, float], Mapping[str, Any]] | None = None
    """(sensing type, noise σ) -> controller keys implied by the sensing unless the file
    sets them."""
    noise_check: Callable[[Any, float], None] | None = None
    """(params, noise σ) -> None; raises ParameterError when the layers are not wider
    than the range noise (§3.6)."""
    scan_perception: Callable[[Any, int], Any] | None = None
    """(params, smoothing beams) -> the 2D scan perception the controller reads; None:
    the chapter-3 :class:`~hybridnav.perception.scan2d.ScanPerception`."""
    sensing_check: Callable[[Any, float], None] | None = None
    """(params, sensing range Rs) -> None; raises ParameterError when Rs is too short for
    the controller (beyond Rs > ra + γ, which every family needs)."""
    map_perception: Callable[[Any, Any], Any] | None = None
    """(world, params) -> the map-based perception the controller reads; None: the
    world's exact map (chapter 4 reads the reshaped map M(O_W, α) instead)."""
    lidar_check: (
        Callable[[Any, Any, Sequence[Sequence[float]], float | None, float | None, Any], None]
        | None
    ) = None
    """(params, world, starts, control_rate, max_speed, sensing) -> None, for
    ``sensing.type: lidar``; raises ParameterError when the scan (its beam spacing, its
    noise) is too coarse for the controller at that rate (chapter 4: a convex corner
    between beams; chapter 5: the exit margin of the landing bound)."""
    keys: tuple[Key, ...] = ()
    """The scenario keys of the type (``controller.<key>``, ``safety_margin`` included),
    declared once in the family's module: the loader's key model, the JSON schema,
    ``hybridnav info`` and the docs' key tables come from them."""
    unicycle: bool = False
    """Whether a ``model: unicycle`` robot can run the controller (§4.7.1)."""
    summary: str = ""
    """One line for ``hybridnav info``: the chapter and what the controller does."""

    def overrides_for(
        self, given: Mapping[str, Any], sensing_type: str, noise_std: float = 0.0
    ) -> dict[str, Any]:
        """The controller keys of a scenario with the sensing's defaults added."""
        implied = self.sensing_defaults(sensing_type, noise_std) if self.sensing_defaults else {}
        return {**implied, **given}


def convex2d_family() -> ControllerFamily:
    from hybridnav.control import convex2d

    return ControllerFamily(
        name="hybrid_convex_2d",
        dimension=2,
        params_for_start=convex2d.params_for_start,
        check_report=convex2d.check_report,
        make_controller=convex2d.HybridConvex2D,
        solver_config=convex2d.solver_config,
        sampled_data_check=convex2d.sampled_data_check,
        sensing_defaults=convex2d.sensing_defaults,
        noise_check=convex2d.noise_check,
        keys=convex2d.KEYS,
        unicycle=True,
        summary="chapter 3: convex obstacles in the plane (Algorithms 1–2)",
    )


def convex3d_family() -> ControllerFamily:
    from hybridnav.control import convex3d

    return ControllerFamily(
        name="hybrid_convex_3d",
        dimension=3,
        params_for_start=convex3d.params_for_start,
        check_report=convex3d.check_report,
        make_controller=convex3d.HybridConvex3D,
        solver_config=convex3d.solver_config,
        sampled_data_check=convex3d.sampled_data_check,
        lidar_check=convex3d.exit_margin_rule,
        keys=convex3d.KEYS,
        summary="chapter 5: convex obstacles in space (Algorithm 5)",
    )


def sphere3d_family() -> ControllerFamily:
    from hybridnav.control import convex3d

    return ControllerFamily(
        name="hybrid_sphere_3d",
        dimension=3,
        params_for_start=convex3d.sphere_params_for_start,
        check_report=convex3d.sphere_check_report,
        make_controller=convex3d.HybridSphere3D,
        solver_config=convex3d.solver_config,
        sampled_data_check=convex3d.sampled_data_check,
        lidar_check=convex3d.exit_margin_rule,
        keys=convex3d.KEYS,
        summary="chapter 5.5: sphere worlds, the law v_s = R(a)P(a)xπ",
    )


def _reshaped_map(world: Any, params: Any) -> Any:
    from hybridnav.perception.reshaped2d import ReshapedMapPerception

    return ReshapedMapPerception(params.reshaped)


def nonconvex2d_family() -> ControllerFamily:
    from hybridnav.control import nonconvex2d

    return ControllerFamily(
        name="hybrid_nonconvex_2d",
        dimension=2,
        params_for_start=nonconvex2d.params_for_start,
        check_report=nonconvex2d.check_report,
        make_controller=nonconvex2d.HybridNonconvex2D,
        solver_config=nonconvex2d.solver_config,
        sampled_data_check=nonconvex2d.sampled_data_check,
        sensing_defaults=nonconvex2d.sensing_defaults,
        noise_check=nonconvex2d.noise_check,
        scan_perception=nonconvex2d.scan_perception,
        sensing_check=nonconvex2d.sensing_check,
        map_perception=_reshaped_map,
        lidar_check=nonconvex2d.corner_step_check,
        keys=nonconvex2d.KEYS,
        unicycle=True,
        summary="chapter 4: non-convex obstacles in the plane, reshaped (Algorithms 3–4)",
    )


# -- the SPEC §4 baselines (control/baselines/families.py) ---------------------------------


def apf_family() -> ControllerFamily:
    from hybridnav.control.baselines import families as b

    return ControllerFamily(
        name="apf",
        dimension=2,
        params_for_start=b.apf_params_for_start,
        check_report=b.apf_check_report,
        make_controller=b.apf_controller,
        solver_config=b.apf_solver_config,
        sampled_data_check=b.apf_sampled_data_check,
        scan_perception=b.scan_obstacles,
        sensing_check=b.apf_sensing_check,
        map_perception=b.map_obstacles,
        keys=b.APF,
        summary="baseline: Khatib's artificial potential field (SPEC §4)",
    )


def navigation_function_family() -> ControllerFamily:
    from hybridnav.control.baselines import families as b

    return ControllerFamily(
        name="navigation_function",
        dimension=2,
        params_for_start=b.nf_params_for_start,
        check_report=b.nf_check_report,
        make_controller=b.nf_controller,
        solver_config=b.nf_solver_config,
        sampled_data_check=b.nf_sampled_data_check,
        sensing_check=b.nf_sensing_check,
        map_perception=b.no_observation,
        keys=b.NAVIGATION_FUNCTION,
        summary="baseline: the Koditschek–Rimon navigation function (1.1) (SPEC §4)",
    )


def separating_hyperplane_family() -> ControllerFamily:
    from hybridnav.control.baselines import families as b

    return ControllerFamily(
        name="separating_hyperplane",
        dimension=2,
        params_for_start=b.sh_params_for_start,
        check_report=b.sh_check_report,
        make_controller=b.sh_controller,
        solver_config=b.sh_solver_config,
        sampled_data_check=b.sh_sampled_data_check,
        scan_perception=b.scan_obstacles,
        sensing_check=b.sh_sensing_check,
        map_perception=b.map_obstacles,
        keys=b.SEPARATING_HYPERPLANE,
        summary="baseline: Arslan–Koditschek separating hyperplanes (SPEC §4)",
    )


# -- end baselines ---------------------------------------------------------------------------


ENTRY_POINT_GROUP = "hybridnav.controllers"
"""The entry-point group where controller families are found (INTERFACE.md)."""

BUILT_IN: Mapping[str, Callable[[], ControllerFamily]] = types.MappingProxyType(
    {
        "hybrid_convex_2d": convex2d_family,
        "hybrid_nonconvex_2d": nonconvex2d_family,
        "hybrid_convex_3d": convex3d_family,
        "hybrid_sphere_3d": sphere3d_family,
        "apf": apf_family,
        "navigation_function": navigation_function_family,
        "separating_hyperplane": separating_hyperplane_family,
    }
)
"""hybridnav's own families, as pyproject.toml declares them in :data:`ENTRY_POINT_GROUP`."""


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
        return _checked(name, BUILT_IN[name], "built in")
    raise KeyError(name)
