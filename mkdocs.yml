# fcp's documentation site: `mkdocs serve` (http://127.0.0.1:8000) or `mkdocs build --strict`
# (what CI runs: .ci/run and tests/architecture/test_docs.py). Needs the `docs` extra (or `test`).
site_name: fcp
site_description: Declarative engine for spacecraft AOCS flight control procedures
docs_dir: docs
strict: true
# broken links and anchors between pages fail the strict build
validation:
  links: {not_found: warn, anchors: warn, absolute_links: warn, unrecognized_links: warn}

theme:
  name: material
  # No web fonts: the site builds and reads offline (the system's fonts are used).
  font: false
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.suggest
  palette:
    - scheme: default
      toggle: {icon: material/weather-night, name: Dark mode}
    - scheme: slate
      toggle: {icon: material/weather-sunny, name: Light mode}

extra_css:
  - stylesheets/extra.css

nav:
  - Home: index.md
  - Operators: operators.md
  - Procedure authors: authors.md
  - CI: ci.md
  - Interfaces to mission control systems: interfaces.md
  - Campaigns: campaigns.md
  - Missions and procedures:
      - missions/index.md
      - Rosetta: missions/rosetta.md
      - Mars Express: missions/mars-express.md
      - Galileo FOC: missions/galileo-foc.md
  - Algorithms reference:
      - algorithms/index.md
      - Attitude, slews and guidance: algorithms/attitude.md
      - Ephemerides, trajectories and time: algorithms/ephemerides.md
      - Thrusters and propellant: algorithms/propulsion.md
      - In-flight calibrations: algorithms/calibrations.md
      - Star tracker blinding contingencies: algorithms/contingency.md
      - Galileo FOC orbit and LEOP: algorithms/galileo.md
      - Simulators of dry runs: algorithms/simulators.md
  - Source documents: sources.md
  - Architecture: architecture.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences:
      # ```mermaid blocks are left as <pre class="mermaid"> for material to render in the browser
      custom_fences:
        - name: mermaid
          class: mermaid
          format: !!python/name:pymdownx.superfences.fence_code_format

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # griffe reads the source, never imports it. The repository keeps fcp.algorithms in the
          # top-level algorithms/ folder (pyproject.toml package-dir), which the editable install's
          # path mapping does not give griffe: docs/.api/fcp/algorithms is a symlink to it, so that
          # the objects are named by their import paths, fcp.algorithms.<module>.<function>.
          paths: [docs/.api]
          options:
            # afm_exit_quaternion's "Parameters" section refers to afm_entry_quaternion's in prose
            # ("As :func:`afm_entry_quaternion`, ..."), which the numpy parser reads as a parameter "As"
            extensions:
              - docs/.api/tolerated_docstrings.py:
                  objects:
                    fcp.algorithms.flyby.afm_exit_quaternion:
                      warn_unknown_params: false
                      warn_missing_types: false
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true

# `mkdocs serve` rebuilds when a docstring changes too
watch:
  - algorithms
