"""Deep-RL baselines beside tile coding: PPO and DQN against Q-learning and Sarsa at equal hours.

  keepaway-mj baselines --algo ppo,dqn --hours 15 --seeds 3 [--visions full,quantised]

Needs the optional extra `deep` (pip install "keepaway-mj[deep]"; see `deep_rl`).  For each
vision and each seed k (`grid.run_seed(seed, k)`: a sweep's seeds, Figure 7's), `out` holds

  VISION/ALGO/seed_K/           an SB3 run and its greedy evaluation (`deep_rl.DeepJob`)
  VISION/LEARNER/seed_K/        a `learn` run with the learner's defaults and its greedy
                                evaluation, exactly as a sweep runs it
  benchmarks/GAME/hand/seed_K/  the hand-coded policy on the seed's starts

Every method is judged by its greedy evaluation after `hours` of training: `greedy_episodes`
episodes of its final policy without exploration, on the same starts for every method
(`seeding.derive(seed, "greedy")`), since the methods explore differently while they train
(PPO samples its policy, DQN ends at ε = 0.05, Q-learning at ε = 0, Sarsa at ε = 0.01).
Then, per vision, over seeds:

  baselines.md, baselines.csv  one row per method: the greedy mean, the mean of the last
                               1,000 training episodes and greedy / hand-coded (per seed),
                               each with its 95% t-interval, and Welch's p against each
                               tile-coding learner's greedy means
  curves.png                   one panel per vision: every method's training curve against
                               simulated hours, mean and 95% band over seeds
  baselines.json               all of it

A finished job is skipped and an interrupted learn run resumes from its checkpoint (an
interrupted SB3 run starts again), so re-running the command finishes the table.
"""

import dataclasses
import pathlib

import numpy as np

from keepaway_mj import __version__, atomic
from keepaway_mj.configs import TaskConfig, option
from keepaway_mj.experiments import curves, deep_rl, learning, statistics, sweep
from keepaway_mj.experiments.sweep import grid, jobs, report
from keepaway_mj.learning import LEARNERS
from keepaway_mj.records import runs
from keepaway_mj.tasks.vision import VISIONS

HAND = "hand"


@dataclasses.dataclass(frozen=True)
class BaselinesConfig(sweep.RunsConfig):
  """SB3's algorithms and the tile-coding learners, each per vision and seed, and hand-coded."""

  algo: str = option(",".join(deep_rl.ALGOS), "deep-RL algorithms, comma-separated (known: "
                     f"{', '.join(deep_rl.ALGOS)})", metavar="A,B")
  learners: str = option(",".join(LEARNERS), "tile-coding learners to compare with, "
                         f"comma-separated (known: {', '.join(LEARNERS)})", metavar="L,M")
  visions: str = option("full,quantised", "visions, comma-separated (known: "
                        f"{', '.join(VISIONS)})", metavar="V,W")
  out: str = option("results/baselines", "the results folder", path="folder")

  def check(self) -> None:
    super().check()
    self.algos(), self.learner_names(), self.vision_names()
    deep_rl.require()       # before any work: the message names the extra

  def algos(self) -> list:
    return names(self.algo, deep_rl.ALGOS, "algo")

  def learner_names(self) -> list:
    return names(self.learners, LEARNERS, "learners")

  def vision_names(self) -> list:
    return names(self.visions, VISIONS, "visions")

  def methods(self) -> list:
    """The tile-coding learners, then the algorithms: the table's rows in each vision."""
    return self.learner_names() + self.algos()


def names(text: str, known, what: str) -> list:
  """The comma-separated names in `text`, each one of `known`; ValueError naming `what`."""
  found = [n.strip() for n in str(text).split(",")]
  if not all(found):
    raise ValueError(f"{what} must be comma-separated names, got {text!r}")
  for n in found:
    if n not in known:
      raise ValueError(f"{what}: unknown name {n!r}; known: {', '.join(known)}")
  if len(set(found)) != len(found):
    raise ValueError(f"{what} names one twice: {text!r}")
  return found


def total_hours(config: BaselinesConfig) -> float:
  """The simulated hours of training in all (a progress bar's total)."""
  return config.hours * config.seeds * len(config.vision_names()) * len(config.methods())


def plan(config: BaselinesConfig) -> dict:
  """Every job by folder: per vision, each learner and algorithm × seed, and hand-coded × seed."""
  planned = {}
  for vision in config.vision_names():
    game = TaskConfig(vision=vision).game()      # the game a learn run of this vision plays
    for k in range(config.seeds):
      seed = grid.run_seed(config.seed, k)
      for learner in config.learner_names():
        c = learning.LearnConfig(learner=learner, vision=vision, hours=config.hours, seed=seed)
        c.check()
        folder = f"{vision}/{learner}/seed_{k}"
        planned[folder] = jobs.LearnJob(folder, c, config.greedy_episodes)
      for algo in config.algos():
        folder = f"{vision}/{algo}/seed_{k}"
        planned[folder] = deep_rl.DeepJob(folder, algo, game, config.hours, seed,
                                          config.greedy_episodes)
      folder = bench_folder(game, k)
      planned[folder] = jobs.BenchmarkJob(folder, HAND, config.bench_episodes, seed, game)
  return planned


def bench_folder(game, k: int) -> str:
  return f"benchmarks/{jobs.game_name(game)}/{HAND}/seed_{k}"


def run(config: BaselinesConfig, progress=None, engine=None) -> dict:
  """Runs (or finishes) every job, then writes the table and figure; returns baselines.json's.

  `progress.update(hours)` counts simulated training hours; `engine` (tests) replaces the
  one `config` names.
  """
  config.check()
  planned = plan(config)
  with runs.locked(config.out):
    return summarize(config, planned, sweep.play(config, planned, progress, engine))


def summarize(config: BaselinesConfig, planned: dict, lost=()) -> dict:
  """Reads every finished job's files (all checked first), writes the summaries; returns them."""
  root = pathlib.Path(config.out)
  tile = config.learner_names()
  visions, rows, played = {}, [], {}
  for vision in config.vision_names():
    game = TaskConfig(vision=vision).game()
    hand = [report._read(root / bench_folder(game, k) / "summary.json",
                         report.BENCHMARK_SUMMARY)["mean_s"] for k in range(config.seeds)]
    per_seed = {}
    for method in config.methods():
      per_seed[method] = []
      for k in range(config.seeds):
        folder = root / vision / method / f"seed_{k}"
        r = report._read(folder / "summary.json", report.RUN_SUMMARY)
        g = report._read(folder / "greedy" / "summary.json", report.GREEDY_SUMMARY)
        played.setdefault(vision, {}).setdefault(method, []).append(
            report._curve(folder, r["episodes"]))
        per_seed[method].append({"greedy": g["mean_s"], "final": r["final_mean_s"],
                                 "over_hand": g["mean_s"] / hand[k], "wall_s": r.get("wall_s"),
                                 "episodes": r["episodes"], "hold": g.get("hold_fraction")})
    hand_mean, hand_ci = statistics.mean_interval(hand)
    visions[vision] = {"hand": {"mean_s": hand_mean, "ci95_s": hand_ci, "per_seed": hand},
                       "per_seed": per_seed}
    for method in config.methods():
      rows.append(_row(vision, method, per_seed, tile))
  result = {"config": dataclasses.asdict(config), "keepaway_mj": __version__,
            "versions": deep_rl.versions(), "visions": visions, "summary": rows,
            "lost_workers": list(lost)}
  atomic.write_text(root / "baselines.csv", report._csv(rows, ["vision", "method"]))
  atomic.write_text(root / "baselines.md", markdown(result))
  plot(config, played, result, root / "curves.png")
  atomic.write_json(root / "baselines.json", result)
  return result


def _row(vision: str, method: str, per_seed: dict, tile: list) -> dict:
  """One method's statistics over seeds in one vision, and Welch's test against each learner."""
  runs_ = per_seed[method]
  row = {"vision": vision, "method": method, "seeds": len(runs_)}
  for key in ("greedy", "final", "over_hand", "wall_s"):
    row[f"{key}_mean"], row[f"{key}_ci95"] = statistics.mean_interval([r[key] for r in runs_])
  for learner in tile:
    row[f"p_vs_{learner}"] = statistics.welch([r["greedy"] for r in runs_],
                                              [r["greedy"] for r in per_seed[learner]])["p"]
  return row


def label(method: str) -> str:
  return LEARNERS.label(method) if method in LEARNERS else deep_rl.ALGOS.label(method)


def markdown(result: dict) -> str:
  """baselines.md: a table per vision, means over seeds with 95% t-intervals."""
  config = result["config"]
  tile = names(config["learners"], LEARNERS, "learners")
  pm, lines = statistics.format_interval, []
  window = learning.LearnConfig.window
  for vision, v in result["visions"].items():
    lines += [f"**{vision} vision**, {config['hours']:g} simulated hours, {config['seeds']} seeds; "
              f"hand-coded {pm(v['hand']['mean_s'], v['hand']['ci95_s'])}", "",
              f"| method | greedy | last {window:,} training episodes | greedy / hand-coded | " +
              " | ".join(f"Welch p vs {t}" for t in tile) + " | wall s per run |",
              "|---" * (5 + len(tile)) + "|"]
    for r in (r for r in result["summary"] if r["vision"] == vision):
      lines.append(f"| {label(r['method'])}, `{r['method']}` | "
                   f"{pm(r['greedy_mean'], r['greedy_ci95'])} | "
                   f"{pm(r['final_mean'], r['final_ci95'])} | "
                   f"{pm(r['over_hand_mean'], r['over_hand_ci95'], '')} | " +
                   " | ".join("—" if t == r["method"] else statistics.format_p(r[f"p_vs_{t}"])
                              for t in tile) +
                   f" | {pm(r['wall_s_mean'], r['wall_s_ci95'], '', 0)} |")
    lines.append("")
  lines.append(f"Means over seeds with 95% t-intervals. Greedy: {config['greedy_episodes']} "
               "episodes of the final policy without exploration, on the same starts for every "
               "method; Welch's two-sided t-test on the per-seed greedy means; greedy / "
               f"hand-coded per seed, hand-coded over {config['bench_episodes']} episodes of "
               "the seed's starts.")
  return "\n".join(lines) + "\n"


def plot(config: BaselinesConfig, played: dict, result: dict, path) -> None:
  """One panel per vision: each method's mean training curve with its 95% band over seeds,
  hand-coded as a line."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  grid_ = np.linspace(0, config.hours, report.GRID_POINTS)
  shortest = min(len(r) for by_method in played.values() for runs_ in by_method.values()
                 for r in runs_)
  window = max(1, min(config.smooth, shortest // 5))
  fig, axes = plt.subplots(1, len(played), figsize=(6.2 * len(played), 4.6), sharey=True,
                           squeeze=False)
  for ax, (vision, by_method) in zip(axes[0], played.items()):
    for method, runs_ in by_method.items():
      mean, half = statistics.band([curves.smoothed(r, window, grid_) for r in runs_], grid_)
      (line,) = ax.plot(grid_, mean, linewidth=1.2, label=label(method))
      if config.seeds > 1:
        ax.fill_between(grid_, mean - half, mean + half, color=line.get_color(), alpha=0.2,
                        linewidth=0)
    hand = result["visions"][vision]["hand"]["mean_s"]
    ax.axhline(hand, color="grey", linestyle="--", linewidth=1, label=f"hand-coded ({hand:.1f} s)")
    ax.set_title(f"{vision} vision", fontsize=10)
    ax.set_xlabel("training time (simulated hours)")
    ax.set_xlim(0, config.hours)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="lower right")
  axes[0][0].set_ylabel(f"episode length (s), mean of the last {window} episodes")
  game = TaskConfig().game()
  fig.suptitle(f"{game.keepers}v{game.takers} keepaway: deep RL (SB3's defaults) beside tile "
               f"coding, {config.seeds} seeds, mean and 95% band", fontsize=10)
  fig.tight_layout()
  atomic.save_figure(fig, path, dpi=150)
  plt.close(fig)
