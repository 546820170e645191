site_name: crowdnav
site_description: Crowd-aware robot navigation research, batched and reproducible
repo_url: https://github.com/crowdnav/crowdnav
docs_dir: docs
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
markdown_extensions:
  - admonition
  - tables
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.snippets: {base_path: ["."], check_paths: true}
hooks:
  - docs/hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options: {show_source: false, docstring_style: google, show_root_heading: true, members_order: source,
                    show_if_no_docstring: false, filters: ["!^_"]}
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts:
      - The layers: concepts/layers.md
      - Simulator: concepts/simulator.md
      - Environments: concepts/envs.md
      - Policies: concepts/policies.md
      - Training: concepts/training.md
      - Evaluation: concepts/evaluation.md
      - Sweeps: concepts/sweeps.md
  - How-to guides:
      - Add a component as a plugin: howto/plugin.md
      - Train PPO with a curriculum: howto/ppo-curriculum.md
      - Run a sweep on a Ray cluster: howto/ray-sweep.md
      - Evaluate among real pedestrians: howto/real-pedestrians.md
      - Plan with a learned predictor: howto/learned-lookahead.md
      - Read a report: howto/report.md
  - Reference:
      - Command line: reference/cli.md
      - Python API: reference/api.md
  - Results: results.md
  - Benchmarks: benchmarks.md
