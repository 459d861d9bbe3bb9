"""World kinds a campaign's ``worlds[].kind`` names: registered random-world generators.

A :class:`WorldKind` bundles what a campaign needs of one generator: the schema of its
``params`` (a pydantic model, so a campaign file is checked key by key), the generator
itself (a seeded :class:`numpy.random.Generator` and the checked params in, a
:class:`~hybridnav.world.World` in the target frame out) and the half-width of the cube
``[−extent, extent]^d`` its starts are drawn from.  Other generators register with
:func:`register_world_kind`; nothing else dispatches on the kind name.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from hybridnav.world import World

__all__ = [
    "WorldKind",
    "register_world_kind",
    "sample_starts",
    "world_kind",
    "world_kind_names",
]

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
Count = Annotated[int, Field(ge=0)]


class KindParams(BaseModel):
    """Base of a generator's ``params`` schema: unknown keys refused, strict types."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class _SizedParams(KindParams):
    """What the rejection samplers of :mod:`hybridnav.campaign.worlds` and
    :mod:`hybridnav.campaign.worlds3d` share."""

    n_obstacles: Count = 6
    extent: Positive = 10.0
    size: Annotated[list[Positive], Field(min_length=2, max_length=2)] = [0.5, 2.0]
    """[R_min, R_max]: the radius of the disk (ball) each obstacle is drawn inside."""
    min_separation: Positive = 1.5
    """Lower bound on d(O_i, O_j) (and d(O_0, O_i)): r̄ > min_separation."""
    target_clearance: Positive = 1.0
    """Lower bound on d(0, O_i)."""
    max_tries: Annotated[int, Field(ge=1)] = 2000

    @model_validator(mode="after")
    def _size_ordered(self) -> _SizedParams:
        if self.size[0] > self.size[1]:
            raise ValueError(f"size: [R_min, R_max] needs R_min ≤ R_max, got {self.size}")
        if self.size[1] >= self.extent:
            raise ValueError(
                f"size: R_max = {self.size[1]} must be smaller than extent = {self.extent}"
            )
        return self


class Convex2DParams(_SizedParams):
    """``kind: convex_2d`` — :func:`~hybridnav.campaign.worlds.random_convex_world_2d`."""

    shapes: Annotated[list[Literal["disk", "ellipse", "polygon", "box"]], Field(min_length=1)] = [
        "disk",
        "ellipse",
        "polygon",
        "box",
    ]


class Convex3DParams(_SizedParams):
    """``kind: convex_3d`` — :func:`~hybridnav.campaign.worlds3d.random_convex_world_3d`."""

    extent: Positive = 8.0
    shapes: Annotated[
        list[Literal["sphere", "ellipsoid", "box", "polytope"]], Field(min_length=1)
    ] = ["sphere", "ellipsoid", "box", "polytope"]
    workspace: Literal["box", "sphere"] | None = None


class Sphere3DParams(_SizedParams):
    """``kind: sphere_3d`` — :func:`~hybridnav.campaign.worlds3d.random_sphere_world_3d`."""

    extent: Positive = 8.0
    bounded: bool = True
    """W = B_extent(0) (a sphere world, §5.5); false: unbounded R³."""


class Nonconvex2DParams(KindParams):
    """``kind: nonconvex_2d`` —
    :func:`~hybridnav.campaign.worlds_nonconvex.random_nonconvex_world_2d`: L, U, C,
    star and notched obstacles, admissible for (α, ra) by construction (Assumptions
    4.1–4.2, Lemma 4.3, checked for every obstacle placed).  Give the α and ra = r + rs
    of the chapter-4 controller that runs on them."""

    alpha: Positive
    ra: Positive
    n_obstacles: Count = 8
    extent: Positive = 10.0
    size: Annotated[list[Positive], Field(min_length=2, max_length=2)] = [1.0, 2.2]
    shapes: Annotated[list[Literal["L", "U", "C", "star", "notched"]], Field(min_length=1)] = [
        "L",
        "U",
        "C",
        "star",
        "notched",
    ]
    fuse_prob: Annotated[float, Field(ge=0.0, le=1.0)] = 0.35
    bounded: bool = False
    wall_fuse_prob: Annotated[float, Field(ge=0.0, le=1.0)] = 0.25
    target_clearance: Positive | None = None
    max_tries: Annotated[int, Field(ge=1, le=100_000)] = 300

    @model_validator(mode="after")
    def _rules(self) -> Nonconvex2DParams:
        if not self.ra < self.alpha:
            raise ValueError(f"ra: must be smaller than alpha = {self.alpha} (Lemma 4.3: α > ra)")
        if self.size[0] > self.size[1]:
            raise ValueError(f"size: [R_min, R_max] needs R_min ≤ R_max, got {self.size}")
        if self.size[1] >= self.extent:
            raise ValueError(
                f"size: R_max = {self.size[1]} must be smaller than extent = {self.extent}"
            )
        return self


@dataclass(frozen=True)
class WorldKind:
    """One ``worlds[].kind``: its params schema, its generator, its start region."""

    name: str
    dimension: int
    params_model: type[KindParams]
    generate: Callable[[np.random.Generator, Any], World]
    """(rng, checked params) -> a world in the target frame, valid by construction."""
    extent: Callable[[Any], float]
    """checked params -> half-width of the cube starts are drawn from."""
    description: str = ""


def _convex_2d(rng: np.random.Generator, p: Convex2DParams) -> World:
    from hybridnav.campaign.worlds import random_convex_world_2d

    return random_convex_world_2d(
        rng,
        n_obstacles=p.n_obstacles,
        extent=p.extent,
        size=(p.size[0], p.size[1]),
        min_separation=p.min_separation,
        target_clearance=p.target_clearance,
        shapes=tuple(p.shapes),
        max_tries=p.max_tries,
    )


def _convex_3d(rng: np.random.Generator, p: Convex3DParams) -> World:
    from hybridnav.campaign.worlds3d import random_convex_world_3d

    return random_convex_world_3d(
        rng,
        n_obstacles=p.n_obstacles,
        extent=p.extent,
        size=(p.size[0], p.size[1]),
        min_separation=p.min_separation,
        target_clearance=p.target_clearance,
        shapes=tuple(p.shapes),
        max_tries=p.max_tries,
        workspace=p.workspace,
    )


def _sphere_3d(rng: np.random.Generator, p: Sphere3DParams) -> World:
    from hybridnav.campaign.worlds3d import random_sphere_world_3d

    return random_sphere_world_3d(
        rng,
        n_obstacles=p.n_obstacles,
        extent=p.extent,
        size=(p.size[0], p.size[1]),
        min_separation=p.min_separation,
        target_clearance=p.target_clearance,
        max_tries=p.max_tries,
        bounded=p.bounded,
    )


def _nonconvex_2d(rng: np.random.Generator, p: Nonconvex2DParams) -> World:
    from hybridnav.campaign.worlds_nonconvex import random_nonconvex_world_2d

    return random_nonconvex_world_2d(
        rng,
        p.alpha,
        p.ra,
        n_obstacles=p.n_obstacles,
        extent=p.extent,
        size=(p.size[0], p.size[1]),
        shapes=tuple(p.shapes),
        fuse_prob=p.fuse_prob,
        bounded=p.bounded,
        wall_fuse_prob=p.wall_fuse_prob,
        target_clearance=p.target_clearance,
        max_tries=p.max_tries,
    )


def _extent(p: Any) -> float:
    return float(p.extent)


_KINDS: dict[str, WorldKind] = {
    k.name: k
    for k in (
        WorldKind(
            "convex_2d",
            2,
            Convex2DParams,
            _convex_2d,
            _extent,
            "convex obstacles in [−extent, extent]², Assumption 3.1 by construction",
        ),
        WorldKind(
            "convex_3d",
            3,
            Convex3DParams,
            _convex_3d,
            _extent,
            "convex obstacles in [−extent, extent]³, Assumption 5.1 by construction",
        ),
        WorldKind(
            "nonconvex_2d",
            2,
            Nonconvex2DParams,
            _nonconvex_2d,
            _extent,
            "non-convex obstacles in [−extent, extent]², admissible for (alpha, ra)",
        ),
        WorldKind(
            "sphere_3d",
            3,
            Sphere3DParams,
            _sphere_3d,
            _extent,
            "spherical obstacles in the ball B_extent(0) (a sphere world, §5.5)",
        ),
    )
}


def register_world_kind(kind: WorldKind, *, replace: bool = False) -> None:
    """Make ``kind`` available to campaign files as ``worlds[].kind: <kind.name>``.

    Registering happens at import time, so a kind must be registered by a module the
    campaign's worker processes also import (e.g. this package's ``__init__``).
    """
    if kind.name in _KINDS and not replace:
        raise ValueError(f"world kind {kind.name!r} is already registered")
    if kind.dimension not in (2, 3):
        raise ValueError(f"world kind {kind.name!r}: dimension must be 2 or 3")
    _KINDS[kind.name] = kind


def world_kind(name: str) -> WorldKind:
    """The registered kind of that name; KeyError if there is none."""
    return _KINDS[name]


def world_kind_names() -> tuple[str, ...]:
    """The registered kind names, sorted."""
    return tuple(sorted(_KINDS))


def path_distance(world: World, p: np.ndarray) -> float:
    """min_i d(Ls(p, 0), O_i): how close the straight path from p to the target (the
    origin) passes to the obstacles (O_0 not counted); inf without obstacles."""
    scene = world.scene
    c = [float(v) for v in p]
    zero = [0.0] * len(c)
    return min(
        (float(scene.segment_distance(i, *c, *zero)) for i in range(scene.n_obstacles)),
        default=math.inf,
    )


def sample_starts(
    rng: np.random.Generator,
    world: World,
    n: int,
    extent: float,
    clearance: float,
    min_distance: float,
    max_tries: int = 200_000,
    blocked_within: float | None = None,
) -> np.ndarray:
    """n starts drawn uniformly from [−extent, extent]^d, one at a time, keeping those at
    least ``clearance`` from every obstacle and from ∂W, and at least ``min_distance``
    from the target (the origin); with ``blocked_within``, only those whose straight
    path to the target passes within that distance of an obstacle
    (:func:`path_distance`).

    Points are accepted in draw order, so the first k starts of n are the k starts of
    a call with n = k: a campaign can grow ``per_world`` and keep its earlier rows.
    Raises RuntimeError if fewer than n points are found in ``max_tries`` draws.
    """
    d = world.dimension
    scene = world.scene
    out = np.empty((n, d))
    found = 0
    for _ in range(max_tries):
        if found == n:
            break
        p = rng.uniform(-extent, extent, d)
        if math.sqrt(float(p @ p)) < min_distance:
            continue
        if scene.clearance(*(float(v) for v in p)) < clearance:
            continue
        if blocked_within is not None and path_distance(world, p) > blocked_within:
            continue
        out[found] = p
        found += 1
    if found < n:
        raise RuntimeError(
            f"found only {found} of {n} starts with clearance ≥ {clearance:g} in {max_tries} draws"
        )
    return out


def grid_starts(
    world: World,
    n: int,
    extent: float,
    clearance: float,
    min_distance: float,
    blocked_within: float | None = None,
) -> np.ndarray:
    """The points of the n × n grid (n per axis in 3D: n³) over [−extent, extent]^d with
    at least ``clearance`` from every obstacle and ∂W and ``min_distance`` from the target
    (for maps of where each controller arrives or stalls)."""
    d = world.dimension
    scene = world.scene
    axis = np.linspace(-extent, extent, n)
    mesh = np.stack(np.meshgrid(*([axis] * d), indexing="ij"), axis=-1).reshape(-1, d)
    keep = [
        i
        for i, p in enumerate(mesh)
        if math.sqrt(float(p @ p)) >= min_distance
        and scene.clearance(*(float(v) for v in p)) >= clearance
        and (blocked_within is None or path_distance(world, p) <= blocked_within)
    ]
    return np.asarray(mesh[keep], dtype=float).reshape(len(keep), d)
