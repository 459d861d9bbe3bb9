"""A campaign file's schema and the checked :class:`Campaign` it becomes.

The pydantic models of the file (:class:`CampaignFile` and its parts, as in
docs/campaign-format.md) and the immutable result of loading it (:class:`Campaign`, its
world groups and controllers), which every other part of a campaign — the plan, the
runs, the store, the report — works with.  Loading a file is :mod:`.spec`'s.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from hybridnav.campaign.kinds import KindParams
from hybridnav.errors import ScenarioError
from hybridnav.scenario.model import UNICYCLE_KEYS, NonNegative, Positive, StrictModel

__all__ = [
    "Campaign",
    "CampaignError",
    "CampaignFile",
    "CampaignSensing",
    "ControllerEntry",
    "StartsRule",
    "WorldGroup",
    "run_seed",
]


class CampaignError(ScenarioError):
    """A campaign file is invalid: ``file: key: rule (line N)``, as for scenarios."""


# --------------------------------------------------------------------------------------
# The schema.
# --------------------------------------------------------------------------------------

Name = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.+-]+$")]


class RobotModel(StrictModel):
    """``robot``: the body radius r every run uses, an optional speed bound, and the
    kinematic model (as in a scenario file; a unicycle's heading per start)."""

    radius: NonNegative
    max_speed: Positive | None = None
    model: Literal["single_integrator", "unicycle"] = "single_integrator"
    heading_deg: Annotated[float, Field(allow_inf_nan=False)] | Literal["random"] | None = None
    """unicycle only: θ(0) in degrees for every start, or ``random`` (the default): drawn
    per start, uniform in [−180, 180), from ``default_rng([seed + j, 2, k])``."""
    max_turn_rate: Positive | None = None
    kappa_nu: Positive | None = None
    kappa_omega: Positive | None = None
    n: Annotated[int, Field(ge=1)] | None = None


UNICYCLE_ROBOT_KEYS = UNICYCLE_KEYS
"""The robot keys that apply to ``model: unicycle`` only (those of a scenario file)."""


MAX_BEAMS = 36_000
"""The most beams a 2D scan (or azimuths of a 3D scan) may have: resolution ≥ 0.01°."""


class SensingModel(StrictModel):
    """``sensing``: how every run of the campaign perceives the world (as in a scenario
    file, plus ``dropout``); ``seed`` is the campaign's noise seed, from which each run's
    own seed is derived (:func:`run_seed`)."""

    type: Literal["map", "lidar"] = "map"
    range: Positive | None = None
    resolution_deg: Annotated[float, Field(ge=360.0 / MAX_BEAMS, le=180.0)] | None = None
    elevation_resolution_deg: Annotated[float, Field(ge=0.1, le=90.0)] | None = None
    noise_std: NonNegative = 0.0
    dropout: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.0
    """The fraction of beams dropped (NaN), each independently (Lidar2D/Lidar3D.dropout)."""
    smoothing_beams: Annotated[int, Field(ge=1)] | None = None
    seed: Annotated[int, Field(ge=0)] = 0


class SimulationModel(StrictModel):
    """``simulation``: horizon, step, time model, goal tolerance and stall test of every
    run (the keys of a scenario file's ``simulation``)."""

    t_max: Positive = 200.0
    dt: Positive = 0.01
    goal_tolerance: Positive = 0.05
    control_rate: Positive | None = None
    """Hz: the sampled-data time model (sensor and control at this rate); None: continuous."""
    stall_window: Positive | None = 10.0
    stall_distance: Positive = 0.01


class StartsModel(StrictModel):
    """``worlds[].starts``: ``per_world`` random starts, or a ``grid`` of starts."""

    per_world: Annotated[int, Field(ge=1)] | None = None
    grid: Annotated[int, Field(ge=2)] | None = None
    clearance: NonNegative = 0.5
    """Least distance from a start to any obstacle and ∂W, beyond the robot radius."""
    min_distance: NonNegative = 1.0
    """Least distance from a start to the target."""
    extent: Positive | None = None
    """Half-width of the cube starts are drawn from (default: the kind's extent)."""
    blocked_within: NonNegative | None = None
    """Keep only starts whose straight path to the target passes within this distance of
    an obstacle (so a run has to avoid it); None: any start."""


class WorldGroupModel(StrictModel):
    """One item of ``worlds``: ``count`` worlds of one kind, seeded."""

    kind: str
    name: Name | None = None
    count: Annotated[int, Field(ge=1)] = 1
    seed: Annotated[int, Field(ge=0)] | None = None
    role: Literal["sample", "map"] = "sample"
    params: dict[str, Any] = Field(default_factory=dict)
    starts: StartsModel = Field(default_factory=StartsModel)


class ControllerModel(StrictModel):
    """One item of ``controllers``: a registered controller type and its keys."""

    type: str
    name: Name | None = None
    safety_margin: Positive | None = None
    params: dict[str, Any] = Field(default_factory=dict)
    worlds: Annotated[list[str], Field(min_length=1)] | None = None
    expect_reached: bool = False
    expect_verdicts: bool = False


class CampaignFile(StrictModel):
    """The whole document."""

    name: Name | None = None
    description: str | None = None
    robot: RobotModel
    sensing: SensingModel = Field(default_factory=SensingModel)
    simulation: SimulationModel = Field(default_factory=SimulationModel)
    worlds: Annotated[list[WorldGroupModel], Field(min_length=1)]
    controllers: Annotated[list[ControllerModel], Field(min_length=1)]


TOP_LEVEL_KEYS = tuple(CampaignFile.model_fields)

ADDED_DEFAULTS: dict[str, Any] = {"sensing": SensingModel().model_dump()}
"""Keys added after the first campaigns ran, at their defaults: the fingerprint leaves
them out (:attr:`Campaign.fingerprint`), so the rows of an older campaign keep theirs."""
ADDED_SIMULATION_DEFAULTS: dict[str, Any] = {
    k: v
    for k, v in SimulationModel().model_dump().items()
    if k in ("control_rate", "stall_window", "stall_distance")
}
ADDED_ROBOT_DEFAULTS: dict[str, Any] = {"model": "single_integrator"} | {
    k: None for k in UNICYCLE_ROBOT_KEYS
}

# --------------------------------------------------------------------------------------
# The checked result.
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StartsRule:
    """How the starts of each world of a group are drawn (see :mod:`.kinds`)."""

    per_world: int | None
    grid: int | None
    clearance: float
    """Least distance to obstacles and ∂W, robot radius included (radius + the file's)."""
    min_distance: float
    extent: float
    blocked_within: float | None = None
    """Only starts x with min_i d(Ls(x, 0), O_i) ≤ this (None: any)."""


@dataclass(frozen=True)
class WorldGroup:
    """``count`` worlds of one kind; world j is drawn with seed ``seed + j``."""

    name: str
    kind: str
    dimension: int
    count: int
    seed: int
    role: str
    params: KindParams
    starts: StartsRule

    def world_seed(self, j: int) -> int:
        """The seed of the group's world j."""
        return self.seed + j


@dataclass(frozen=True)
class ControllerEntry:
    """One controller of the campaign: a registered family with its keys."""

    name: str
    type: str
    dimension: int
    safety_margin: float | None
    params: Mapping[str, Any] = field(hash=False)
    worlds: tuple[str, ...]
    """The groups it runs on."""
    expect_reached: bool
    expect_verdicts: bool = False
    """The campaign exits with status 1 unless every verdict of every run of this
    controller holds (a run it rejects does not count)."""


@dataclass(frozen=True)
class CampaignSensing:
    """``sensing`` checked: the perception of every run.  A run's own noise seed is
    :func:`run_seed` of ``seed`` and its key."""

    type: str = "map"
    range: float | None = None
    resolution_deg: float | None = None
    elevation_resolution_deg: float | None = None
    noise_std: float = 0.0
    dropout: float = 0.0
    smoothing_beams: int | None = None
    seed: int = 0


def run_seed(sensing_seed: int, world_seed: int, start_index: int) -> int:
    """The noise seed of one run: a 32-bit number drawn by ``numpy.random.SeedSequence``
    from (the campaign's ``sensing.seed``, the world's seed, the start's index).

    It depends on the run's world and start only, not on its place in the plan, so a
    grown or reordered campaign keeps it; the controllers run on one world and start
    see the same noise.  The run's scenario file (``violations/*.yaml``) carries it as
    its ``sensing.seed``: its one start draws the same scans.
    """
    seq = np.random.SeedSequence([int(sensing_seed), int(world_seed), int(start_index)])
    return int(seq.generate_state(1, dtype=np.uint32)[0])


@dataclass(frozen=True)
class Campaign:
    """A validated campaign: what to run, and the fingerprint of what defines its rows."""

    name: str
    description: str
    radius: float
    max_speed: float | None
    t_max: float
    dt: float
    goal_tolerance: float
    groups: tuple[WorldGroup, ...]
    controllers: tuple[ControllerEntry, ...]
    normalized: Mapping[str, Any] = field(hash=False, repr=False)
    """The file with every default filled in (JSON-ready)."""
    source: Path | None = None
    sensing: CampaignSensing = field(default_factory=CampaignSensing)
    control_rate: float | None = None
    """Hz of the sampled-data time model; None: the continuous model."""
    stall_window: float | None = 10.0
    stall_distance: float = 0.01
    model: str = "single_integrator"
    heading_deg: float | str | None = None
    """model: unicycle: θ(0) in degrees, or ``"random"`` (per start); None otherwise."""
    unicycle: Any = None
    """model: unicycle: the :class:`~hybridnav.control.unicycle.UnicycleParams`."""

    def group(self, name: str) -> WorldGroup:
        for g in self.groups:
            if g.name == name:
                return g
        raise KeyError(name)

    @property
    def fingerprint(self) -> str:
        """A hash of what decides the rows' values.

        Leaves out ``name``, ``description``, ``worlds[].count``, ``starts.per_world``,
        ``expect_reached`` and ``expect_verdicts``: growing a campaign keeps its earlier
        rows (world j's seed and the first k starts of a world do not depend on the
        counts).  The keys added after the first campaigns (``sensing``, the unicycle's
        robot keys, ``control_rate`` and the stall keys) count only when they differ
        from their defaults, so the campaigns written before them keep their
        fingerprint.
        """
        spec = json.loads(json.dumps(self.normalized))
        # keys added after the first campaigns ran: at their defaults they are left out,
        # so the rows of a campaign written before them keep their fingerprint
        for key, default in ADDED_DEFAULTS.items():
            if spec.get(key) == default:
                spec.pop(key)
        for key, default in ADDED_SIMULATION_DEFAULTS.items():
            if spec["simulation"].get(key) == default:
                spec["simulation"].pop(key)
        for key, default in ADDED_ROBOT_DEFAULTS.items():
            if spec["robot"].get(key) == default:
                spec["robot"].pop(key)
        spec.pop("name", None)
        spec.pop("description", None)
        for g in spec["worlds"]:
            g.pop("count", None)
            g["starts"].pop("per_world", None)
            if g["starts"].get("blocked_within") is None:  # added later: default left out
                g["starts"].pop("blocked_within", None)
        for c in spec["controllers"]:
            c.pop("expect_reached", None)
            c.pop("expect_verdicts", None)
        blob = json.dumps(spec, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(blob.encode()).hexdigest()[:16]
