"""The plan of a campaign: its runs, each identified by its key, and the worlds and
starts they run on.

Every run is identified by its key (world group, world index, start index, controller)
and depends on nothing but the campaign and that key: world j of a group is drawn from
``numpy.random.default_rng(seed + j)``, its starts from ``default_rng([seed + j, 1])``.
A process keeps the last few worlds it built (:func:`world_and_starts`).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from hybridnav.campaign.kinds import grid_starts, sample_starts, world_kind
from hybridnav.campaign.model import Campaign, WorldGroup
from hybridnav.world import World

__all__ = ["RunTask", "plan_tasks", "runs_planned", "task_key", "world_and_starts"]


_CACHE_SIZE = 8
_WORLDS: OrderedDict[tuple[str, int], tuple[World, np.ndarray]] = OrderedDict()


@dataclass(frozen=True)
class RunTask:
    """One run: indices into the campaign's groups and controllers, world and start."""

    group: int
    world: int
    start: int
    controller: int


def _group_key(g: WorldGroup) -> str:
    return f"{g.kind}|{g.params.model_dump_json()}|{g.seed}|{g.starts}"


def world_and_starts(group: WorldGroup, j: int) -> tuple[World, np.ndarray]:
    """World j of a group and its starts (target frame), memoised per process."""
    key = (_group_key(group), j)
    hit = _WORLDS.get(key)
    if hit is not None:
        _WORLDS.move_to_end(key)
        return hit
    seed = group.world_seed(j)
    world = world_kind(group.kind).generate(np.random.default_rng(seed), group.params)
    s = group.starts
    if s.grid is not None:
        starts = grid_starts(world, s.grid, s.extent, s.clearance, s.min_distance, s.blocked_within)
    else:
        assert s.per_world is not None
        starts = sample_starts(
            np.random.default_rng([seed, 1]),
            world,
            s.per_world,
            s.extent,
            s.clearance,
            s.min_distance,
            blocked_within=s.blocked_within,
        )
    _WORLDS[key] = (world, starts)
    while len(_WORLDS) > _CACHE_SIZE:
        _WORLDS.popitem(last=False)
    return world, starts


def plan_tasks(campaign: Campaign) -> list[RunTask]:
    """Every run of the campaign, ordered by group, world, start, then controller.

    Grid groups need their worlds to know how many starts are free; random groups
    have ``per_world`` starts per world.
    """
    tasks: list[RunTask] = []
    for gi, g in enumerate(campaign.groups):
        ctrls = [ci for ci, c in enumerate(campaign.controllers) if g.name in c.worlds]
        if not ctrls:
            continue
        for j in range(g.count):
            if g.starts.grid is not None:
                n = len(world_and_starts(g, j)[1])
            else:
                assert g.starts.per_world is not None
                n = g.starts.per_world
            for k in range(n):
                tasks.extend(RunTask(gi, j, k, ci) for ci in ctrls)
    return tasks


def task_key(campaign: Campaign, t: RunTask) -> tuple[str, int, int, str]:
    """The row key of a task (names, so reordering the file keeps the rows)."""
    return (
        campaign.groups[t.group].name,
        t.world,
        t.start,
        campaign.controllers[t.controller].name,
    )


def runs_planned(campaign: Campaign) -> int:
    """Rows the campaign has when complete (grid groups: counted from their worlds,
    which needs the worlds)."""
    return len(plan_tasks(campaign))
