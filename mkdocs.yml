site_name: seamirror
site_description: Real-time sea surfaces as a rippled Fresnel mirror of a world-space polar environment map
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  notes/
  data/

theme:
  name: material
  font: false  # no web fonts: the site builds and reads offline
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

hooks:
  - scripts/mkdocs_hooks.py

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            docstring_style: google
            show_if_no_docstring: false
            heading_level: 2

markdown_extensions:
  - admonition
  - pymdownx.details
  - pymdownx.superfences
  - tables
  - toc:
      permalink: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn

nav:
  - Home: index.md
  - Guide:
      - Install: guide/install.md
      - Render and passes: guide/render.md
      - Skies: guide/skies.md
      - The sun at the horizon: guide/sun.md
      - Waves: guide/waves.md
      - Weather (depth, swell, Beaufort): guide/weather.md
      - The air and the round Earth: guide/air.md
      - Water colour and Fresnel: guide/water.md
      - The surface as data: guide/surface.md
      - Clips: guide/animate.md
      - The viewer: guide/view.md
      - Ground truth and baselines: guide/compare.md
      - Glitter and sparkles: guide/glitter.md
      - Sparkle statistics: guide/sparkle-stats.md
      - Python API: guide/python-api.md
      - Pipeline plug-ins: guide/plugins.md
  - Reference:
      - Command line: reference/cli.md
      - Scene files: reference/scene.md
      - Package layout: reference/layout.md
      - Layers and contracts: architecture.md
      - API: reference/api/index.md
  - Theory:
      - Conventions: theory/conventions.md
      - The emboss shift: theory/emboss.md
      - Modern shading and glint: theory/modern.md
      - Sky models: theory/sky.md
      - Wave model: theory/waves.md
  - Validation: validation.md
  - Performance: performance.md
  - Development: development.md
  - Changelog: changelog.md
