"""The paper's Figure 7 over seeds: five learning settings, each on the same seeds, with bands.

Four learning rates around the paper's best and one run at 1/8 with 1% forced random
actions, all with full 360° noise-free vision (Section 6), each over `seeds` seeds (the
paper shows one run per setting).  It is a sweep (`keepaway_mj.experiments.sweep`) of
these five settings, with the benchmark policies tagged "figure7" as horizontal lines:
`curves.png` is the figure, with a 95% band per setting, and `summary.md`, `seeds.csv`
and `sweep.json` hold the numbers.

`QuickConfig` is the same figure in under a minute of CPU, with its own folder
(`results/figure7-quick`): short runs, fewer benchmark and greedy episodes.
"""

import dataclasses

from keepaway_mj.configs import option
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import figures, learning, sweep
from keepaway_mj.experiments.sweep import report

RUNS = ({"alpha": 1 / 32}, {"alpha": 1 / 16}, {"alpha": 1 / 8}, {"alpha": 1 / 4},
        {"alpha": 1 / 8, "epsilon": 0.01})
BENCHMARKS = POLICIES.tagged("figure7")


@dataclasses.dataclass(frozen=True)
class Figure7Config(sweep.RunsConfig):
  """The main job: the five settings of `RUNS` over the same seeds, and the benchmarks."""

  out: str = option("results/figure7", "the results folder", path="folder")

  def settings(self) -> dict:
    """Each setting's learn settings by folder name (full vision, as in Section 6)."""
    return {run_name(s): {**s, "vision": "full"} for s in RUNS}


def _preset(name: str, default) -> dataclasses.Field:
  """Figure7Config's field `name` (its help, checks) with another default."""
  field = next(f for f in dataclasses.fields(Figure7Config) if f.name == name)
  return dataclasses.field(default=default, metadata=field.metadata)


@dataclasses.dataclass(frozen=True)
class QuickConfig(Figure7Config):
  """Figure 7 in under a minute of CPU once the kernels are compiled: the same settings and
  seeds, 45-minute runs, fewer benchmark and greedy episodes, and a folder of its own, so that
  it never mixes with a full run's (whose runs, 15 hours long, differ in their config)."""

  hours: float = _preset("hours", 0.75)
  bench_episodes: int = _preset("bench_episodes", 100)
  greedy_episodes: int = _preset("greedy_episodes", 50)
  smooth: int = _preset("smooth", 100)
  out: str = _preset("out", "results/figure7-quick")


def run_name(settings: dict) -> str:
  name = f"alpha_1_{round(1 / settings['alpha'])}"
  return name + (f"_eps_{settings['epsilon']:g}" if settings.get("epsilon") else "")


def run(config: Figure7Config, progress=None, engine=None) -> dict:
  """Runs (or finishes) the five settings × seeds and the benchmarks; returns sweep.json's."""
  base = learning.LearnConfig(vision="full")
  what = figures.label({"learner": base.learner, **figures.game_settings(base.game())})
  return sweep.run(config, config.settings(), BENCHMARKS, progress,
                   title=report.default_title(config.seeds, f"Figure 7: {what}"), engine=engine)


def table(result: dict) -> str:
  """The settings over seeds, then every run."""
  return report.table(result) + "\n\n" + report.seeds_table(result)
