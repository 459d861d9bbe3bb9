"""The geometry layer imports nothing above it (docs/architecture.md).

Every import of every module under ``hybridnav/geometry/``, lazy ones inside functions
and ``TYPE_CHECKING`` blocks included, names the standard library, a third-party
package, ``hybridnav.geometry`` itself, or a leaf helper of the package — a module
that imports nothing of hybridnav (``hybridnav.errors``, the numba helpers): never
``hybridnav.world`` or the layers above.  And no submodule imports its own package's
``__init__`` (which imports every submodule: a cycle).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import hybridnav.geometry

GEOMETRY = Path(hybridnav.geometry.__file__).parent
PACKAGE = GEOMETRY.parent


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, imported module) for every import statement of a file, at any depth."""
    out: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{path.name}:{node.lineno}: relative import"
            out.append((node.lineno, node.module or ""))
    return out


MODULES = sorted(GEOMETRY.glob("*.py"))


def _is_leaf(module: str) -> bool:
    """A hybridnav module (outside geometry) that imports nothing of hybridnav."""
    rel = Path(*module.split(".")[1:])
    path = PACKAGE / rel.with_suffix(".py")
    if not path.is_file():
        return False  # a package (its __init__ imports its modules) or no module at all
    return not any(m == "hybridnav" or m.startswith("hybridnav.") for _, m in _imports(path))


def test_the_geometry_package_has_its_modules() -> None:
    names = {p.stem for p in MODULES}
    assert {"__init__", "reshaping", "scene2d", "shapes2d", "scene3d", "shapes3d"} <= names


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_geometry_imports_nothing_above_it(path: Path) -> None:
    for line, module in _imports(path):
        if module == "hybridnav" or module.startswith("hybridnav."):
            inside = module.startswith("hybridnav.geometry.")
            assert inside or _is_leaf(module), f"{path.name}:{line} imports {module}"
            if path.name != "__init__.py":
                assert module != "hybridnav.geometry", (
                    f"{path.name}:{line} imports the package's __init__; import the "
                    "sibling module that defines the name"
                )
