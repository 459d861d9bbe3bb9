"""The controller keys are declared once (control/keys.py, each family's KEYS); the
loader's key model, the unknown-key check, ``hybridnav info`` and the key tables of
docs/scenario-format.md are generated from the declarations, and held to them here.

The docs' tables sit between ``<!-- keys: TYPE -->`` and ``<!-- end keys -->``; after a
change to a declaration, regenerate them with

    python tests/control/test_keys.py --update
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

from hybridnav import cli
from hybridnav.control.keys import Key, check_unique, key_names, markdown_table
from hybridnav.control.registry import family, family_names
from hybridnav.errors import ParameterError
from hybridnav.scenario import controller_key_model

DOC = Path(__file__).resolve().parents[2] / "docs" / "scenario-format.md"
BLOCK = re.compile(r"<!-- keys: (\w+) -->\n(.*?)\n<!-- end keys -->", re.S)
DOCUMENTED = (
    "hybrid_convex_2d",
    "hybrid_convex_3d",
    "hybrid_nonconvex_2d",
    "apf",
    "navigation_function",
    "separating_hyperplane",
)
"""One table per family module (hybrid_sphere_3d shares hybrid_convex_3d's keys)."""


@pytest.mark.parametrize("ctype", sorted(family_names()))
def test_the_key_model_is_the_declaration(ctype: str) -> None:
    """Every declared key but safety_margin is a field of the loader's model, no more."""
    keys = family(ctype).keys
    assert "safety_margin" in key_names(keys)
    assert set(controller_key_model(ctype).model_fields) == key_names(keys) - {"safety_margin"}


@pytest.mark.parametrize("ctype", sorted(family_names()))
def test_params_for_start_refuses_an_undeclared_key(ctype: str) -> None:
    """The family's own unknown-key check uses the same declaration."""
    fam = family(ctype)
    with pytest.raises(ParameterError) as info:
        fam.params_for_start(None, 0.1, None, {"not_a_key": 1.0}, (1.0, 1.0))
    assert info.value.key == "not_a_key"


def test_a_name_declared_twice_is_refused() -> None:
    k = Key("gamma", "γ", "positive", default="1", rule="> 0")
    with pytest.raises(ValueError, match="declared twice"):
        check_unique("x", (k, k))
    with pytest.raises(ValueError, match="choices"):
        Key("m", "m", "choice", default="1", rule="1 or −1")


def test_the_docs_tables_are_generated_from_the_declarations() -> None:
    found = dict(BLOCK.findall(DOC.read_text(encoding="utf-8")))
    assert sorted(found) == sorted(DOCUMENTED)
    for ctype in DOCUMENTED:
        assert found[ctype] == markdown_table(family(ctype).keys), (
            f"{ctype}: the table in {DOC.name} is not the declaration's; run "
            "python tests/control/test_keys.py --update"
        )


def test_info_lists_every_type_and_its_keys(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["info", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["controllers"]
    assert sorted(c["type"] for c in listed) == sorted(family_names())
    assert cli.main(["info", "hybrid_nonconvex_2d", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert [k["key"] for k in info["keys"]] == [k.name for k in family("hybrid_nonconvex_2d").keys]
    band_exit = next(k for k in info["keys"] if k["key"] == "band_exit")
    assert band_exit["choices"] == ["gamma", "alpha"]
    assert cli.main(["info", "hybrid_nonconvex_2d"]) == 0
    assert "alpha (positive, m): α (4.4)" in capsys.readouterr().out
    assert cli.main(["info", "hybrid_convex2d"]) == 2
    assert "did you mean 'hybrid_convex_2d'" in capsys.readouterr().err


def _update() -> None:
    text = DOC.read_text(encoding="utf-8")

    def table(m: re.Match[str]) -> str:
        body = markdown_table(family(m.group(1)).keys)
        return f"<!-- keys: {m.group(1)} -->\n{body}\n<!-- end keys -->"

    DOC.write_text(BLOCK.sub(table, text), encoding="utf-8")
    print(f"wrote the key tables of {DOC}")


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        sys.exit("usage: python tests/control/test_keys.py --update")
    _update()
