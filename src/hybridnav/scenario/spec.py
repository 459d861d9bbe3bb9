"""The checked result of loading a scenario: :class:`Scenario` and its parts.

Everything past :func:`~hybridnav.scenario.load_scenario` works with these plain,
already-checked, immutable (and picklable: a Scenario travels to worker processes)
values.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:  # the world (and geometry, numba) is imported only when a file is built
    from hybridnav.world import World

__all__ = ["FrozenMapping", "Scenario", "SensingSpec", "SimulationSpec", "spec_from_model"]

T = TypeVar("T")


def spec_from_model(cls: type[T], model: Any) -> T:
    """The frozen dataclass ``cls`` holding the values of a validated model's keys of
    the same names (``sensing`` -> :class:`SensingSpec`, ``simulation`` ->
    :class:`SimulationSpec`, a campaign's ``sensing`` -> its CampaignSensing)."""
    assert dataclasses.is_dataclass(cls)
    return cls(**{f.name: getattr(model, f.name) for f in dataclasses.fields(cls)})


class FrozenMapping(Mapping[str, Any]):
    """A read-only, picklable mapping (``types.MappingProxyType`` cannot be pickled,
    and a Scenario must travel to worker processes)."""

    __slots__ = ("_data",)
    _data: dict[str, Any]

    def __init__(self, items: Mapping[str, Any] | Iterable[tuple[str, Any]] = ()) -> None:
        object.__setattr__(self, "_data", dict(items))

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("FrozenMapping is read-only")

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenMapping, (self._data,))

    def __repr__(self) -> str:
        return f"FrozenMapping({self._data!r})"


@dataclass(frozen=True)
class SimulationSpec:
    """``simulation``: t_max and dt in seconds, control_rate in Hz (None: continuous)."""

    t_max: float = 600.0
    dt: float = 0.01
    control_rate: float | None = None
    goal_tolerance: float = 0.05
    stall_window: float | None = 10.0
    """A run that stays within ``stall_distance`` of one point this long, away from the
    target, ends ``stalled`` (SPEC §5); None: never."""
    stall_distance: float = 0.01
    max_wall_time: float = 600.0
    """Wall-clock seconds one run may take (an addition): a run still going after this
    long is stopped."""


@dataclass(frozen=True)
class SensingSpec:
    """``sensing``: ``map`` (exact geometry) or ``lidar`` (range Rs, beam spacing, noise)."""

    type: str = "map"
    range: float | None = None
    resolution_deg: float | None = None
    noise_std: float = 0.0
    seed: int = 0
    elevation_resolution_deg: float | None = None
    smoothing_beams: int | None = None
    """Beams averaged into each range before the perception's minimum (None: 5 with
    noise, 1 without)."""
    dropout: float = 0.0
    """Probability in [0, 1) that a beam is dropped: its range is NaN (an addition)."""


@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    ``world`` is in the target frame (translated by −target, so the target is the
    origin); ``target`` and ``starts`` are in the user's frame.  ``safety_margin`` is rs
    as given, or the controller's default when the file leaves it out.
    ``controller_params`` holds the thesis-named keys the file gave (not the defaults),
    with vectors as tuples.
    """

    name: str
    dimension: int
    target: tuple[float, ...]
    world: World
    """The obstacles and workspace, translated so the target is the origin."""
    radius: float
    starts: tuple[tuple[float, ...], ...]
    model: str
    max_speed: float | None
    controller_type: str
    safety_margin: float
    controller_params: Mapping[str, Any] = field(hash=False)
    sensing: SensingSpec = field(default_factory=SensingSpec)
    simulation: SimulationSpec = field(default_factory=SimulationSpec)
    source: Path | None = None
    description: str = ""
    heading: float = 0.0
    """model: unicycle: the initial heading θ(0) in radians (from ``heading_deg``)."""
    unicycle: Any = None
    """model: unicycle: the :class:`~hybridnav.control.unicycle.UnicycleParams`
    (ν_max = ``max_speed``, ω_max = ``max_turn_rate``, κν, κω, n); None otherwise."""
    start_params: tuple[Any, ...] = field(default=(), hash=False, compare=False, repr=False)
    """The controller family's parameters of every start, as the loader derived and
    checked them (empty for a scenario built in code: :mod:`hybridnav.assembly` derives
    them then)."""
    start_params_key: tuple[Any, ...] = field(default=(), hash=False, compare=False, repr=False)
    """:meth:`params_key` when ``start_params`` were derived: a copy made with other
    starts, keys or world (``dataclasses.replace``) has another key, and its parameters
    are derived again."""

    def params_key(self) -> tuple[Any, ...]:
        """What the parameters of the starts depend on."""
        return (
            self.controller_type,
            self.starts,
            self.target,
            self.radius,
            self.safety_margin,
            tuple(sorted(self.controller_params.items())),
            id(self.world),
            self.sensing.type,
            self.sensing.noise_std,
        )

    @property
    def starts_centered(self) -> tuple[tuple[float, ...], ...]:
        """The starts in the target frame: each start minus the target."""
        return tuple(tuple(a - b for a, b in zip(s, self.target, strict=True)) for s in self.starts)
