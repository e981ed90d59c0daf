site_name: sph1d
site_description: One-dimensional planar, cylindrical and spherical gas dynamics by SPH, verified against exact and reference solutions
docs_dir: docs
strict: true
exclude_docs: |
  tools/
hooks:
  - docs/tools/site_hooks.py

theme:
  name: material
  font: false            # no web fonts: the site reads offline
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      toggle:
        icon: material/weather-night
        name: dark mode
    - scheme: slate
      primary: indigo
      toggle:
        icon: material/weather-sunny
        name: light mode

extra_css:
  - stylesheets/extra.css

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            heading_level: 2
            merge_init_into_class: true
            show_signature_annotations: false
            separate_signature: true
            filters: ["!^_"]

nav:
  - Home: index.md
  - User guide:
      - guide/problems.md
      - guide/command-line.md
      - guide/configuration.md
      - guide/schemes.md
      - guide/boundaries.md
      - guide/eos.md
      - guide/outputs.md
      - guide/studies.md
      - sweeps.md
      - guide/python.md
  - The paper reproduced:
      - Where sph1d departs from the paper: reproduction.md
      - The figures: gallery/index.md
      - The report: gallery/report.md
      - "The paper's scheme beside best": gallery/schemes/index.md
      - "Its report": gallery/schemes/report.md
  - Physics and numerics:
      - The SPH engine: engine.md
      - Speed: speed.md
      - "Exact: Riemann": exact_riemann.md
      - "Exact: Sedov–Taylor": exact_sedov.md
      - "Exact: Noh": exact_noh.md
      - "Exact: Guderley": exact_guderley.md
      - "Exact: homothermal shock": homothermal.md
      - Grid reference solvers: reference.md
  - Developers:
      - Contributing: contributing.md
  - API reference:
      - Overview: api/index.md
      - api/simulation.md
      - api/config.md
      - api/exact.md
      - api/reference.md
      - api/verify.md
      - api/files.md
