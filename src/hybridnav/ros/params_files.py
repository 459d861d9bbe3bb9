"""ROS 2 parameters files on a command line, and which of their values reached a node
(plain Python, no rclpy).

A parameters file applies a section to a node only when the section's key matches the
node's fully qualified name: ``hybridnav:`` matches ``/hybridnav`` but not
``/robot1/hybridnav``, which then starts silently with its defaults (standard ROS 2
behaviour).  ``/**:`` matches every node in every namespace.  The node compares the
parameter names a file sets with the values rclpy actually handed it
(:func:`unapplied_files`) and warns when a file gave it nothing.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["file_parameter_names", "params_files", "unapplied_files"]


def params_files(argv: Sequence[str]) -> list[str]:
    """The paths given as ``--params-file PATH`` inside the ``--ros-args`` sections of a
    command line (a section ends at ``--`` or at the next ``--ros-args``)."""
    files: list[str] = []
    inside = False
    args = list(argv)
    for i, a in enumerate(args):
        if a == "--ros-args":
            inside = True
        elif a == "--":
            inside = False
        elif inside and a == "--params-file" and i + 1 < len(args):
            files.append(args[i + 1])
    return files


def _flatten(prefix: str, doc: Mapping[str, Any]) -> Iterable[str]:
    for k, v in doc.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            yield from _flatten(name + ".", v)
        else:
            yield name


def file_parameter_names(path: str | Path) -> set[str]:
    """Every parameter name a parameters file sets, in any of its node sections
    (``<node key>: {ros__parameters: {...}}``; nested mappings are dotted names).  Empty
    when the file cannot be read or is not a parameters file: rcl itself refuses those."""
    import yaml

    try:
        doc = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return set()
    names: set[str] = set()
    if not isinstance(doc, Mapping):
        return names

    def walk(section: Mapping[str, Any], depth: int) -> None:
        for key, value in section.items():
            if not isinstance(value, Mapping) or depth > 8:
                continue
            if key == "ros__parameters":
                names.update(_flatten("", value))
            else:  # a namespace level: /robot1: {hybridnav: {ros__parameters: ...}}
                walk(value, depth + 1)

    walk(doc, 0)
    return names


def unapplied_files(files: Sequence[str], applied: Iterable[str]) -> list[tuple[str, set[str]]]:
    """The files (with the names they set) none of whose parameters is among ``applied``,
    the names rclpy handed the node: each was given and gave the node nothing."""
    got = set(applied)
    out: list[tuple[str, set[str]]] = []
    for f in files:
        names = file_parameter_names(f)
        if names and not names & got:
            out.append((f, names))
    return out
