"""A griffe extension for the site's API reference (mkdocs.yml, mkdocstrings).

hybridnav's docstrings are written the reStructuredText way: Sphinx roles
(``:func:`hybridnav.runner.run_start```, ``:class:`~hybridnav.world.World```) and literal
blocks introduced by ``::``.  The site renders docstrings as Markdown, where those show
as raw text, so this extension rewrites them as it loads each object: a role becomes a
code span of its target (``~`` keeps the last component, an explicit ``title <target>``
keeps the title) and a trailing ``::`` a colon (the indented block after it is a Markdown
code block already).  Only the rendered page changes; the source is untouched.
"""

from __future__ import annotations

import ast
import re
from typing import Any

import griffe

_ROLE = re.compile(r":(?:py:)?(?:func|meth|class|mod|attr|data|obj|exc|const|term):`(~?)([^`]+)`")
_TRAILING_DOUBLE_COLON = re.compile(r"(\S)::$", re.MULTILINE)
_LONE_DOUBLE_COLON = re.compile(r"^[ \t]*::$", re.MULTILINE)


def _code_span(m: re.Match[str]) -> str:
    target = re.sub(r"\s+", "", m.group(2))  # a role may be broken across lines
    titled = re.fullmatch(r"(.+?)<(.+)>", m.group(2).strip(), re.DOTALL)
    if titled:
        return f"`{' '.join(titled.group(1).split())}`"
    if m.group(1):
        target = target.rsplit(".", 1)[-1]
    return f"`{target}`"


def markdown_of(docstring: str) -> str:
    """The docstring with its Sphinx roles and ``::`` markers in Markdown."""
    text = _ROLE.sub(_code_span, docstring)
    text = _TRAILING_DOUBLE_COLON.sub(r"\1:", text)
    return _LONE_DOUBLE_COLON.sub("", text)


class RstRoles(griffe.Extension):
    """Rewrite each object's docstring with :func:`markdown_of` when it is loaded."""

    def on_instance(
        self,
        *,
        node: ast.AST | griffe.ObjectNode,
        obj: griffe.Object,
        agent: griffe.Visitor | griffe.Inspector,
        **kwargs: Any,
    ) -> None:
        if obj.docstring is not None:
            obj.docstring.value = markdown_of(obj.docstring.value)
