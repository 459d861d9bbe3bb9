"""Where a YAML file comes from: a path, or the name of a file shipped in the package.

Scenarios (``hybridnav/scenarios/*.yaml``) and campaigns (``hybridnav/campaigns/*.yaml``)
are package data, found through :mod:`importlib.resources` (so an installed wheel finds
them too) and loaded by their stem: ``load_scenario("fig3-7")``.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

import yaml

from hybridnav.errors import ScenarioError
from hybridnav.scenario.yaml_io import FILE_KEY

__all__ = [
    "LIST_COMMANDS",
    "read_named_file",
    "shipped_descriptions",
    "shipped_yaml_files",
    "unknown_name_rule",
]


def shipped_yaml_files(folder: str) -> dict[str, Traversable]:
    """The YAML files shipped in the package folder ``folder``, by name (the file stem)."""
    d = resources.files("hybridnav").joinpath(folder)
    if not d.is_dir():
        return {}
    return {
        f.name.rsplit(".", 1)[0]: f
        for f in d.iterdir()
        if f.is_file() and f.name.endswith((".yaml", ".yml"))
    }


def shipped_descriptions(folder: str) -> list[tuple[str, str]]:
    """The files shipped in ``folder`` as (name, description), sorted by name."""
    out = []
    for name, f in sorted(shipped_yaml_files(folder).items()):
        try:
            data = yaml.safe_load(f.read_text(encoding="utf-8"))
        except yaml.YAMLError:
            data = None
        desc = data.get("description") if isinstance(data, Mapping) else None
        out.append((name, " ".join(str(desc).split()) if desc else ""))
    return out


LIST_COMMANDS = {"scenarios": "hybridnav list"}
"""The command that lists the files shipped in a package folder, where there is one."""

_FEW = 8
"""Up to this many shipped files, a refusal lists them all."""


def unknown_name_rule(name: str, shipped: Sequence[str], folder: str, what: str) -> str:
    """The rule for a name that is neither a file nor a shipped file: the closest shipped
    names first ("did you mean 'fig3-7'?"), then the others in brief — all of them when
    there are few, else how many and the command that lists them."""
    near = difflib.get_close_matches(name, shipped, n=3, cutoff=0.6)
    if near:  # the best match, and only those about as close as it
        score = [difflib.SequenceMatcher(None, name, n).ratio() for n in near]
        near = [n for n, r in zip(near, score, strict=True) if r >= score[0] - 0.1]
    rule = f"no such file, and no shipped {what} of that name"
    if near:
        rule += "; did you mean " + " or ".join(repr(n) for n in near) + "?"
    lister = LIST_COMMANDS.get(folder)
    if not shipped:
        return rule + f" (no {what} is shipped)"
    if len(shipped) <= _FEW or lister is None:
        return rule + f" (shipped: {', '.join(shipped)})"
    return rule + f" ({len(shipped)} shipped; `{lister}` lists them)"


def read_named_file(
    path_or_name: str | Path,
    folder: str,
    what: str,
    error: type[ScenarioError] = ScenarioError,
    *,
    directory_hides_shipped: bool = True,
) -> tuple[str, str, Path | None]:
    """The text of a file given by path, or of the file shipped in ``folder`` of that
    name, with the name it is known by (the path's stem, or the shipped name) and its
    path on disk (None for a shipped file not on disk).

    A :class:`~pathlib.Path`, a string ending in ``.yaml``/``.yml``, a string with a path
    separator or a string naming an existing file is read as a file (an existing
    directory too, when ``directory_hides_shipped``: it is refused as a directory); any
    other string is looked up among the shipped files.  ``what`` names the kind of file
    in the messages (``scenario``, ``campaign``); they are raised as ``error``.
    """
    label = str(path_or_name)
    path = Path(path_or_name)
    as_file = (
        isinstance(path_or_name, Path)
        or path.suffix in (".yaml", ".yml")
        or "/" in label
        or "\\" in label
        or (path.exists() if directory_hides_shipped else path.is_file())
    )
    if as_file:
        if not path.is_file():
            rule = f"is a directory, not a {what} file" if path.is_dir() else "no such file"
            raise error(label, FILE_KEY, rule)
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise error(label, FILE_KEY, "is not UTF-8 text") from None
        except OSError as e:
            raise error(label, FILE_KEY, f"cannot be read: {e.strerror or e}") from None
        return text, path.stem, path
    shipped = shipped_yaml_files(folder)
    found = shipped.get(label)
    if found is None and path.is_dir():
        raise error(label, FILE_KEY, f"is a directory, not a {what} file")
    if found is None:
        raise error(label, FILE_KEY, unknown_name_rule(label, sorted(shipped), folder, what))
    source = Path(str(found)) if isinstance(found, Path) else None
    return found.read_text(encoding="utf-8"), label, source
