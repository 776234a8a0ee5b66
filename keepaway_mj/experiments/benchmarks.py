"""The benchmark policies evaluated: every policy in `decisions.policies.POLICIES`.

Every policy plays the same seeded starts.  Writes `benchmarks.json`, `histograms.png`
(the paper's Figure 8), one `.kwy` log per policy and `config.json` to the results folder.
"""

import dataclasses
import math
import pathlib

import numpy as np

from keepaway_mj import atomic, seeding
from keepaway_mj.configs import TaskConfig, option
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import figures
from keepaway_mj.play.game import Game
from keepaway_mj.play.recorders import Durations, KwyLog
from keepaway_mj.play.runner import Runner

# Figure 8 gives no bins; ours are 1 s wide up to 30 s, the same for every panel.
BINS_S = np.arange(0.0, 31.0, 1.0)


@dataclasses.dataclass(frozen=True)
class BenchmarksConfig(TaskConfig):
  """An evaluation of every registered benchmark policy on the same seeded starts."""

  episodes: int = option(500, "episodes per policy", positive=True)
  out: str = option("results/benchmarks", "the results folder", path="folder")


def summarize(ends) -> dict:
  """Mean, 95% interval half-width, median and end reasons of episode durations (s)."""
  return describe([e.duration_s for e in ends], [e.reason for e in ends])


def describe(durations_s, reasons) -> dict:
  """`summarize` of durations (s) and end reasons, as a `.kwy` log gives them."""
  d = np.array(durations_s, dtype=float)
  reasons = list(reasons)
  return {"mean_s": float(d.mean()),
          "ci95_s": float(1.96 * d.std(ddof=1) / math.sqrt(len(d))) if len(d) > 1 else math.nan,
          "median_s": float(np.median(d)), "episodes": len(d),
          "taken_fraction": reasons.count("taken") / len(d),
          "out_fraction": reasons.count("out") / len(d),
          "durations_s": [round(float(x), 1) for x in d]}


def evaluate(policy: str, episodes: int, seed: int, game: Game = Game(), progress=None,
             recorders=()):
  """Plays `episodes` episodes of one benchmark policy in `game`; returns their `EpisodeEnd`s."""
  env = game.task(seed)
  team = game.team(policies.make(policy, game.keepers, game.takers,
                                 seed=seeding.derive(seed, "policy")))
  durations = Durations()
  Runner(env, team, [durations, *recorders]).run(episodes, progress)
  return durations.ends


def plot_histograms(results: dict, path) -> None:
  """Figure 8: one histogram of episode lengths per policy, same bins and axes.

  The last bin holds every episode from its left edge on, and says what share that is; a
  dashed line marks each policy's mean, keyed with the bars above the panels."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  names, tail = list(results), BINS_S[-2]
  fig, axes = plt.subplots(len(names), 1, figsize=(6, 1.9 * len(names) + 0.5), sharex=True,
                           sharey=True, squeeze=False, layout="constrained")
  top = 0.0
  for ax, name in zip(axes[:, 0], names):
    r = results[name]
    durations = np.minimum(r["durations_s"], BINS_S[-1] - 1e-9)   # the last bin holds the tail
    heights, _, bars = ax.hist(durations, bins=BINS_S, color="tab:blue", edgecolor="white",
                               weights=np.full(len(durations), 1 / len(durations)))
    mean = ax.axvline(r["mean_s"], color="black", linestyle="--", linewidth=1)
    share = figures.tail_share(r["durations_s"], tail)
    ax.annotate(f"{share:.0%} ≥ {tail:g} s", (BINS_S[-1], heights[-4:].max()), xytext=(0, 3),
                textcoords="offset points", ha="right", va="bottom", fontsize=8)
    top = max(top, heights.max())
    ax.set_title(f"{POLICIES.label(name)}: mean {r['mean_s']:.2f} ± {r['ci95_s']:.2f} s, "
                 f"{r['taken_fraction']:.0%} taken, {r['out_fraction']:.0%} out", fontsize=9)
    ax.set_ylabel("share")
  axes[0, 0].set_ylim(0, top * 1.2)        # room for the tail's share above its bar
  axes[-1, 0].set_xlabel(f"episode length (s of simulated time; the last bin holds every "
                         f"episode ≥ {tail:g} s)")
  fig.legend([bars[0], mean], ["share of the episodes in each 1 s bin", "mean (± 95% in the "
             "title)"], loc="outside upper center", ncol=2, fontsize=8, frameon=False)
  figures.save(fig, path)
  plt.close(fig)


def table(results: dict) -> str:
  """A plain-text table of the results."""
  lines = [f"{'policy':24s} {'mean s':>7s} {'±95%':>6s} {'median':>7s} {'taken':>6s} {'out':>5s} "
           f"{'episodes':>8s}"]
  for name, r in results.items():
    lines.append(f"{POLICIES.label(name):24s} {r['mean_s']:7.2f} {r['ci95_s']:6.2f} "
                 f"{r['median_s']:7.2f} {r['taken_fraction']:6.0%} {r['out_fraction']:5.0%} "
                 f"{r['episodes']:8d}")
  return "\n".join(lines)


def run(config: BenchmarksConfig, progress=None) -> dict:
  """Evaluates each policy and writes the results folder `config.out`; returns the results."""
  config.check()
  out, game = pathlib.Path(config.out), config.game()
  atomic.write_json(out / "config.json", {
      "experiment": "benchmarks", "episodes": config.episodes, "seed": config.seed,
      "policies": list(POLICIES), "task": {**game.settings(), "seed": config.seed},
      "takers_strategy": game.takers_strategy})
  results = {}
  for name in POLICIES:
    if progress is not None:
      progress.set_description(name)
    log = KwyLog(out / f"{name}.kwy")
    results[name] = summarize(evaluate(name, config.episodes, config.seed, game, progress, [log]))
    log.close()
  atomic.write_json(out / "benchmarks.json", results)
  plot_histograms(results, out / "histograms.png")
  return results
