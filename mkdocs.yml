# The documentation site: `pip install -e ".[docs]" && mkdocs build --strict` (CI builds it so).
site_name: ATEKS
site_description: Declarative state charts and a 2.5D simulator for intelligent-wheelchair navigation
docs_dir: docs
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - mkdocs_hooks.py
nav:
  - Tutorial: tutorial.md
  - Charts: charts.md
  - Behaviors: behaviors.md
  - Plugins: plugins.md
  - Perception: perception.md
  - Simulator: simulator.md
  - People: people.md
  - Learning: learning.md
  - ROS 2: ros2.md
  - Sweeps: sweeps.md
  - Maps: maps.md
  - Goals: goals.md
  - Testing: testing.md
  - Architecture: architecture.md
  - CLI reference: cli.md
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
