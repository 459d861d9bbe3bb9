"""What a controller family declares, once, in its own module (:class:`ControllerFamily`).

A family is one ``controller.type``: its name and dimension, its keys (declared once,
:mod:`hybridnav.control.keys`), how its parameters are derived from the world for a
start, its load-time checks, its map and scan perceptions, its solver settings and the
figures it draws.  Each family module declares its family at its bottom (as shapely's
types register themselves), and :mod:`hybridnav.control.registry` finds it through the
entry-point group ``hybridnav.controllers``; nothing else dispatches on the type name.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from hybridnav.control.keys import Key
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
    compiled_law: str | None = None
    """``"module:function"`` of the family's compiled law, called as
    ``function(params, world, perception) -> CompiledLaw | None``
    (:mod:`hybridnav.hybrid.compiled`; imported only when a run starts): a run it takes
    is simulated by the compiled episode, any other on the Python reference."""
    figures: str | None = None
    """``"module:function"`` of the figures a run of the family draws, called as
    ``function(scenario, result, out_dir, resolution=…) -> list[Path]`` (imported only
    when figures are drawn); None: the paths, the distance and the norm of every family."""

    def overrides_for(
        self, given: Mapping[str, Any], sensing_type: str, noise_std: float = 0.0
    ) -> dict[str, Any]:
        """The controller keys of a scenario with the sensing's defaults added."""
        implied = self.sensing_defaults(sensing_type, noise_std) if self.sensing_defaults else {}
        return {**implied, **given}
