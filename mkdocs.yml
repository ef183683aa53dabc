site_name: sphfw
site_description: A plugin-style Smoothed Particle Hydrodynamics framework
docs_dir: docs
# under /build/, which git ignores
site_dir: build/site
theme:
  name: readthedocs
  navigation_depth: 3
extra_css:
  - css/extra.css

# docs/scripts/ regenerate the reports' figures and docs/hooks/ builds the reference: neither is
# part of the site.
exclude_docs: |
  scripts/
  hooks/

hooks:
  - docs/hooks/reference.py

markdown_extensions:
  - toc:
      permalink: true

# Every broken link or anchor is a warning, so `mkdocs build --strict` fails on it.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Getting started: index.md
  - User guide: user_guide.md
  - Choosing parameters: parameters.md
  - Theory: theory.md
  # expanded by docs/hooks/reference.py into the generated pages, one per plugin family
  - Config reference: reference/index.md
  - Writing plugins: plugin_authors.md
  - Architecture: architecture.md
  - Validation: validation.md
  - Density formulations: density_formulations.md
  - Speed against accuracy: tradeoff.md
  - Stability: stability.md
  - Reliability: reliability.md
  - Performance: performance.md
  - Benchmarks: benchmarks.md
