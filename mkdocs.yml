# The docs site: `mkdocs serve` to read it locally, `mkdocs build --strict` in CI (a warning, a
# broken link or anchor, or a page left out of the nav fails the build).
site_name: adaptleg
site_description: Adaptive torque control of robot legs driven by linear ball-screw actuators
docs_dir: docs
strict: true
theme:
  name: material
  features: [navigation.sections, navigation.top, content.code.copy, search.suggest]
  palette:
    - scheme: default
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - tables
  - admonition
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.snippets: {base_path: ["."], check_paths: true}
hooks:
  - docs_hooks/example_report.py  # example-report.html: adaptleg report --quick, generated
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            # Our Args name grouped parameters ("q, dq: ...") and leave types to the signatures.
            docstring_options: {warn_unknown_params: false, warn_missing_types: false}
            show_source: false
            show_root_heading: true
            members_order: source
            show_submodules: true
            filters: ["!^_"]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - Simulate the THOR leg: tutorials/simulate-thor.md
      - Bring your own leg: tutorials/your-own-leg.md
      - Compare controllers: tutorials/compare-controllers.md
      - Sweep printed variations: tutorials/sweep-variations.md
      - Run the real leg through the boards: tutorials/real-leg.md
  - Guides:
      - The library: library.md
      - The leg file: leg-file.md
      - The thesis reproduced: experiments.md
      - Robustness and URDF legs: robustness.md
      - A second physics, MuJoCo: physics.md
      - "Data out: MATLAB, Foxglove, CSV": data-out.md
      - Hardware: hardware.md
  - Design:
      - Design document: design.md
      - Host link protocol: protocol.md
      - Source layout: layout.md
      - Speed: speed.md
      - Benchmark history: benchmarks.md
  - API reference:
      - models: reference/models.md
      - control: reference/control.md
      - estimation: reference/estimation.md
      - simulation: reference/simulation.md
      - scenarios: reference/scenarios.md
      - analysis: reference/analysis.md
      - studies: reference/studies.md
      - identification: reference/identification.md
      - firmware: reference/firmware.md
      - link: reference/link.md
      - hardware: reference/hardware.md
