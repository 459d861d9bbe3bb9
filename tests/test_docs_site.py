"""The documentation site (mkdocs.yml over docs/): every page is in the nav, the nav names
only pages that exist, every relative link in docs/ names a file that ships with the site
(inside docs/), the gallery shows every committed image, and the API pages name modules that
exist.  Plain file reads; the strict build itself runs only where the `docs` extra is
installed (`.ci/run` installs it and builds the site with `--strict`)."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
MKDOCS_YML = ROOT / "mkdocs.yml"

_FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
_CODE_SPAN = re.compile(r"(`+)(?:(?!\1).)+?\1", re.DOTALL)
_INLINE_LINK = re.compile(
    r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]"  # the text, one level of brackets inside
    r"\(\s*<?([^()\s<>]*)>?(?:\s+\"[^\"]*\")?\s*\)"  # (target "title")
)
_REF_DEF = re.compile(r"^ {0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s|$)", re.MULTILINE)
_HTML_REF = re.compile(r"<(?:a|img|source|video)\b[^>]*?\b(?:href|src)=\"([^\"]+)\"", re.IGNORECASE)
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")
_API_DIRECTIVE = re.compile(r"^:::\s+(\S+)", re.MULTILINE)


class _Loader(yaml.SafeLoader):
    """mkdocs.yml with its `!!python/...` tags (the toc slugify function) read as None,
    so the file parses without mkdocs or pymdownx installed."""


def _ignore_python_tag(loader: yaml.SafeLoader, suffix: str, node: yaml.Node) -> None:
    return None


_Loader.add_multi_constructor("tag:yaml.org,2002:python/", _ignore_python_tag)


def mkdocs_config() -> dict[str, Any]:
    config = yaml.load(MKDOCS_YML.read_text(encoding="utf-8"), Loader=_Loader)
    assert isinstance(config, dict), "mkdocs.yml is not a mapping"
    return config


def nav_pages(nav: Any) -> list[str]:
    """Every page path in an mkdocs nav (a list of paths and {title: path | list})."""
    pages: list[str] = []
    stack: list[Any] = [nav]
    for _ in range(100_000):  # a bound far above any nav's size
        if not stack:
            return pages
        item = stack.pop()
        if isinstance(item, str):
            if not _SCHEME.match(item):
                pages.append(item)
        elif isinstance(item, list):
            stack.extend(reversed(item))
        elif isinstance(item, dict):
            stack.extend(reversed(list(item.values())))
        else:
            raise AssertionError(f"mkdocs.yml nav: unexpected entry {item!r}")
    raise AssertionError("mkdocs.yml nav: too deep or too long to walk")


def prose(markdown: str) -> str:
    """The text of a Markdown page without fenced code blocks and code spans, where a
    `[x](y)` is code, not a link."""
    kept: list[str] = []
    fence: str | None = None
    for line in markdown.splitlines():
        m = _FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)[0] * len(m.group(1))
            continue
        if fence is not None:
            if m and m.group(1).startswith(fence):
                fence = None
            continue
        kept.append(line)
    return _CODE_SPAN.sub("", "\n".join(kept))


def link_targets(markdown: str) -> list[str]:
    """The targets of the inline links, images, reference definitions and HTML
    href/src attributes of a Markdown page, outside code."""
    text = prose(markdown)
    return [
        m.group(1)
        for pattern in (_INLINE_LINK, _REF_DEF, _HTML_REF)
        for m in pattern.finditer(text)
    ]


def broken_links(page: Path, docs: Path = DOCS) -> list[str]:
    """The relative links of `page` that name no file inside `docs` (what the site
    ships): missing files, directories, absolute paths and links out of docs/.
    External URLs (any scheme) and anchors within the page are not checked here."""
    problems: list[str] = []
    for target in link_targets(page.read_text(encoding="utf-8")):
        if not target or target.startswith("#") or _SCHEME.match(target):
            continue
        path = unquote(target.split("#", 1)[0].split("?", 1)[0])
        if path.startswith("/"):
            problems.append(f"{target}: an absolute path")
            continue
        resolved = (page.parent / path).resolve()
        if not resolved.is_relative_to(docs.resolve()):
            problems.append(f"{target}: outside docs/, so not on the site")
        elif not resolved.is_file():
            problems.append(f"{target}: no such file")
    return problems


def doc_pages() -> list[str]:
    return sorted(p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md"))


def test_every_page_is_in_the_nav_and_the_nav_names_only_pages_that_exist() -> None:
    config = mkdocs_config()
    assert config.get("docs_dir", "docs") == "docs"
    nav = nav_pages(config["nav"])
    assert len(nav) == len(set(nav)), f"pages listed twice in the nav: {nav}"
    missing_from_nav = sorted(set(doc_pages()) - set(nav))
    assert not missing_from_nav, f"docs/ pages not in mkdocs.yml's nav: {missing_from_nav}"
    not_there = sorted(p for p in nav if not (DOCS / p).is_file())
    assert not not_there, f"mkdocs.yml's nav names files docs/ does not have: {not_there}"


@pytest.mark.parametrize("page", doc_pages())
def test_every_relative_link_names_a_file_that_ships(page: str) -> None:
    problems = broken_links(DOCS / page)
    assert not problems, f"docs/{page}: " + "; ".join(problems)


def test_the_gallery_shows_every_committed_image() -> None:
    shown = {
        (DOCS / t).resolve()
        for t in link_targets((DOCS / "gallery.md").read_text(encoding="utf-8"))
    }
    images = sorted(p for p in (DOCS / "images").iterdir() if p.is_file())
    assert images, "docs/images/ is empty"
    left_out = [p.name for p in images if p.resolve() not in shown]
    assert not left_out, f"docs/gallery.md does not show {left_out}"


def test_the_api_pages_name_modules_that_exist() -> None:
    modules = [
        m
        for page in sorted((DOCS / "api").glob("*.md"))
        for m in _API_DIRECTIVE.findall(page.read_text(encoding="utf-8"))
    ]
    assert modules, "docs/api/ has no `::: module` directive"
    unknown = [m for m in modules if importlib.util.find_spec(m) is None]
    assert not unknown, f"docs/api/ documents modules that do not exist: {unknown}"


def test_the_link_checker_finds_what_is_broken(tmp_path: Path) -> None:
    docs = tmp_path / "docs"
    (docs / "images").mkdir(parents=True)
    (docs / "here.md").write_text("# here\n", encoding="utf-8")
    (docs / "images" / "a.png").write_bytes(b"")
    page = docs / "page.md"
    page.write_text(
        "\n".join(
            [
                "[fine](here.md#a-heading) ![fine](images/a.png) [web](https://example.org)",
                "[anchor](#only) [missing](gone.md) [out](../README.md) [abs](/x.md)",
                "`[in code](nowhere.md)` and [dir](images)",
                "```yaml",
                "[in a fence](nowhere.md)",
                "```",
                '<img src="images/b.png"> [ref]: missing-ref.md',
                "[ref2]: <also-missing.md>",
            ]
        ),
        encoding="utf-8",
    )
    found = broken_links(page, docs)
    assert [p.split(":", 1)[0] for p in found] == [
        "gone.md",
        "../README.md",
        "/x.md",
        "images",
        "also-missing.md",
        "images/b.png",
    ], found
    assert nav_pages(["a.md", {"B": [{"c": "c.md"}, "https://x.org"]}]) == ["a.md", "c.md"]


_MKDOCS_INSTALLED = all(
    importlib.util.find_spec(m) is not None for m in ("mkdocs", "material", "mkdocstrings")
)


@pytest.mark.skipif(not _MKDOCS_INSTALLED, reason="the docs extra is not installed")
def test_the_site_builds_strict(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "--site-dir", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert (tmp_path / "api" / "simulation" / "index.html").is_file()


def test_the_api_reference_renders_sphinx_roles_as_code() -> None:
    pytest.importorskip("griffe")
    spec = importlib.util.spec_from_file_location("griffe_rst", DOCS / "hooks" / "griffe_rst.py")
    assert spec is not None and spec.loader is not None
    griffe_rst = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(griffe_rst)
    text = (
        "See :func:`hybridnav.hybrid.solver.\n    simulate_sampled`, :class:`~a.b.World`,"
        " :meth:`the step <Simulation.step>` and ``x``; steps it instead::\n\n    code\n"
    )
    assert griffe_rst.markdown_of(text) == (
        "See `hybridnav.hybrid.solver.simulate_sampled`, `World`,"
        " `the step` and ``x``; steps it instead:\n\n    code\n"
    )
