# The documentation site: `pip install '.[docs]'`, then `mkdocs serve` (or
# `mkdocs build --strict`, as `.ci/run` does). Every page of docs/ is in the nav;
# tests/test_docs_site.py checks that, and that every relative link names a file that ships.
site_name: hybridnav
site_description: >-
  Hybrid feedback robot navigation: move-to-target and obstacle-avoidance modes with
  global convergence guarantees, from a map or a range sensor.
docs_dir: docs
# docs/hooks/: the griffe extension the API reference uses, not a page
exclude_docs: |
  /hooks/
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      toggle:
        icon: material/weather-night
        name: Dark mode
    - scheme: slate
      toggle:
        icon: material/weather-sunny
        name: Light mode

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
      # GitHub's heading anchors keep non-ASCII letters (#admissibility-of-α-...): so do these
      slugify: !!python/object/apply:pymdownx.slugs.slugify {kwds: {case: lower}}
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            # the docstrings' Sphinx roles and `::` blocks, rendered as Markdown
            extensions:
              - docs/hooks/griffe_rst.py:RstRoles
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            heading_level: 2

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Gallery: gallery.md
  - Formats:
      - Scenario files: scenario-format.md
      - Campaign files: campaign-format.md
  - Guides:
      - Your own loop: own-loop.md
      - Controller plug-ins: plugins.md
      - Physics simulation: physics-sim.md
      - ROS 2: ros2.md
  - Background:
      - Architecture: architecture.md
      - Sensor safety: sensor-safety.md
      - Performance: performance.md
  - API reference:
      - api/index.md
      - Controllers:
          - hybridnav.control.base: api/control.base.md
          - hybridnav.control.family: api/control.family.md
          - hybridnav.control.registry: api/control.registry.md
          - hybridnav.control.convex2d: api/control.convex2d.md
          - hybridnav.control.nonconvex2d: api/control.nonconvex2d.md
          - hybridnav.control.convex3d: api/control.convex3d.md
          - hybridnav.control.unicycle: api/control.unicycle.md
      - Running:
          - hybridnav.scenario: api/scenario.md
          - hybridnav.assembly: api/assembly.md
          - hybridnav.runner: api/runner.md
          - hybridnav.simulation: api/simulation.md
      - Worlds and sensing:
          - hybridnav.world: api/world.md
          - hybridnav.geometry: api/geometry.md
          - hybridnav.perception: api/perception.md
      - Hybrid solver:
          - hybridnav.hybrid.solver: api/hybrid.solver.md
          - hybridnav.hybrid.compiled: api/hybrid.compiled.md
