"""The assembler: a loaded scenario keeps the parameters of every start, and one function
turns (scenario, start) into what the run needs."""

from __future__ import annotations

from dataclasses import replace

import pytest

from hybridnav.assembly import assemble, perception_for, scan_perception_2d, start_params
from hybridnav.control.registry import family
from hybridnav.perception.ring2d import RingScanPerception
from hybridnav.perception.scan2d import ScanPerception, SimulatedScanPerception
from hybridnav.scenario import load_scenario


def test_the_loader_keeps_the_parameters_of_every_start() -> None:
    sc = load_scenario("fig3-7")
    assert len(sc.start_params) == len(sc.starts) > 1
    for i in range(len(sc.starts)):
        setup = assemble(sc, i)
        assert setup.params is sc.start_params[i]
        assert setup.start == sc.starts_centered[i]
        fam = family(sc.controller_type)
        again = fam.params_for_start(
            sc.world, sc.radius, sc.safety_margin, dict(sc.controller_params), sc.starts_centered[i]
        )
        assert again == setup.params


def test_a_copy_with_other_starts_derives_its_own() -> None:
    """dataclasses.replace keeps the field; the key tells the parameters are stale."""
    sc = load_scenario("fig3-7")
    moved = replace(sc, starts=(sc.starts[1], sc.starts[0]))
    p = start_params(moved, 0)
    assert p is not sc.start_params[0]
    assert p.s == sc.start_params[1].s  # the first start is the old second one
    other_keys = replace(sc, controller_params={**sc.controller_params, "kappa": 0.1})
    assert start_params(other_keys, 0).kappa == 0.1


@pytest.mark.parametrize(
    ("name", "kind"),
    [("fig3-7", type(None)), ("fig3-7-lidar", ScanPerception), ("fig4-16", RingScanPerception)],
)
def test_the_perception_of_the_sensing(name: str, kind: type) -> None:
    sc = load_scenario(name)
    per = perception_for(sc, sc.start_params[0], 0)
    if kind is type(None):
        assert per is None
        return
    assert isinstance(per, SimulatedScanPerception)
    assert isinstance(per.perception, kind)
    fam = family(sc.controller_type)
    direct = scan_perception_2d(fam, sc.start_params[0], sc.sensing.smoothing_beams,
                                sc.sensing.noise_std)
    assert type(direct) is kind
