# The docs site: `mkdocs build --strict` (the `docs` extra); tests/test_docs.py builds it.
site_name: keepaway-mj
site_description: The RoboCup 3 vs. 2 keepaway testbed on MuJoCo and dm_control
docs_dir: docs
theme:
  name: mkdocs
  # Fonts and scripts from the theme's own files: the site works offline.
  highlightjs: false
markdown_extensions:
  - tables
  - fenced_code
  - toc:
      permalink: false
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Installation: install.md
  - Environments:
      - The task (cycle level): envs/task.md
      - gymnasium (decision level): envs/gymnasium.md
      - PettingZoo: envs/pettingzoo.md
      - Interfaces and tools: tools.md
  - How it works:
      - Skills and world model: skills.md
      - Physics: physics.md
      - Learning: learning.md
      - Speed: speed.md
      - Replays and videos: replays.md
      - The real server harness: server.md
      - Architecture: ARCHITECTURE.md
      - Differences from the paper and the server: differences.md
  - Results:
      - The quick preset: results/quick.md
      - Benchmarks: results/benchmarks.md
      - Beside the real server: results/server.md
      - Figure 7: results/figure7.md
      - Q-learning vs Sarsa: results/q_vs_sarsa.md
      - The framework's own run: results/framework_run.md
      - 4v3 and 5v4: results/games.md
      - Policy evaluation: results/policy_evaluation.md
      - Transfer 3v2 to 4v3: results/transfer.md
      - Deep-RL baselines: results/baselines.md
      - A batched vector env: results/vector.md
