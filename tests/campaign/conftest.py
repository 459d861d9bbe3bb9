"""Shared campaigns of the campaign tests: a tiny one (a few dozen runs) and its rows
from the local process pool, computed once per session."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib
import pytest
import yaml

from hybridnav.control.registry import family_names

matplotlib.use("Agg")

BASELINES = ("apf", "separating_hyperplane", "navigation_function")


def make_tiny_spec() -> dict[str, Any]:
    """Two groups (random starts, and a map over one disk world), the chapter-3 hybrid
    controller twice (with another κ on one group only), and every registered baseline
    (the navigation function on the disk world only)."""
    controllers: list[dict[str, Any]] = [
        {"type": "hybrid_convex_2d", "expect_reached": True},
        {
            "type": "hybrid_convex_2d",
            "name": "hybrid-k05",
            "params": {"kappa": 0.5},
            "worlds": ["mixed"],
        },
    ]
    for b in BASELINES:
        if b in family_names():
            entry: dict[str, Any] = {"type": b}
            if b == "navigation_function":
                entry["worlds"] = ["disks"]
            controllers.append(entry)
    return {
        "name": "tiny",
        "description": "campaign tests",
        "robot": {"radius": 0.2},
        "simulation": {"t_max": 40.0, "dt": 0.01},
        "worlds": [
            {
                "name": "mixed",
                "kind": "convex_2d",
                "count": 2,
                "seed": 7,
                "params": {"n_obstacles": 4, "extent": 5.0, "size": [0.5, 1.5]},
                "starts": {"per_world": 3, "min_distance": 2.0},
            },
            {
                "name": "disks",
                "kind": "convex_2d",
                "role": "map",
                "count": 1,
                "seed": 11,
                "params": {"n_obstacles": 2, "extent": 4.0, "size": [0.5, 1.5], "shapes": ["disk"]},
                "starts": {"grid": 3, "min_distance": 1.5},
            },
        ],
        "controllers": controllers,
    }


def make_micro_spec() -> dict[str, Any]:
    """The tiny campaign's random group only, with the hybrid controller and one
    baseline when registered: about a dozen runs, for tests that run it repeatedly."""
    spec = make_tiny_spec()
    spec["worlds"] = spec["worlds"][:1]
    spec["controllers"] = [
        c
        for c in spec["controllers"]
        if c["type"] in ("hybrid_convex_2d", "apf") and "name" not in c
    ]
    return spec


def _write_spec(tmp: Path, spec: dict[str, Any], name: str = "tiny.yaml") -> Path:
    path = tmp / name
    path.write_text(yaml.safe_dump(spec, sort_keys=False), encoding="utf-8")
    return path


@pytest.fixture
def tiny_spec() -> dict[str, Any]:
    """A fresh copy of the tiny campaign's spec (a dict, to edit)."""
    return make_tiny_spec()


@pytest.fixture
def micro_spec() -> dict[str, Any]:
    """A fresh copy of the micro campaign's spec."""
    return make_micro_spec()


@pytest.fixture
def write_spec() -> Any:
    """write_spec(dir, spec_dict, name="tiny.yaml") -> the YAML file's path."""
    return _write_spec


@pytest.fixture(scope="session")
def tiny_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The tiny campaign run once in this process (its spec is tiny_dir/../tiny.yaml)."""
    from hybridnav.campaign.runner import run_campaign
    from hybridnav.campaign.spec import load_campaign

    tmp = tmp_path_factory.mktemp("tiny")
    campaign = load_campaign(_write_spec(tmp, make_tiny_spec()))
    run_campaign(campaign, tmp / "out", chunk_size=100)
    return tmp / "out"


@pytest.fixture(scope="session")
def micro_pool_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The micro campaign run once on a local process pool of 2 workers (its spec is
    micro_pool_dir/../micro.yaml)."""
    from hybridnav.campaign.executors import LocalPoolExecutor
    from hybridnav.campaign.runner import run_campaign
    from hybridnav.campaign.spec import load_campaign

    tmp = tmp_path_factory.mktemp("micro-pool")
    campaign = load_campaign(_write_spec(tmp, make_micro_spec(), "micro.yaml"))
    with LocalPoolExecutor(2) as ex:
        run_campaign(campaign, tmp / "out", executor=ex, chunk_size=2)
    return tmp / "out"
