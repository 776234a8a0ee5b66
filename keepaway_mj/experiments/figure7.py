"""The paper's Figure 7: five learning runs in parallel, against the benchmark policies.

Four learning rates around the paper's best and one run at 1/8 with 1% forced random
actions, all with full 360° noise-free vision (Section 6).  The benchmarks (the
policies tagged "figure7") are estimated separately in the same setting, and each
run's final policy is evaluated greedily.  Everything goes into one results folder.
"""

import dataclasses
import multiprocessing
import pathlib

from keepaway_mj import atomic, seeding
from keepaway_mj.configs import Config, option, seed_option
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import benchmarks, learning, runs

RUNS = ({"alpha": 1 / 32}, {"alpha": 1 / 16}, {"alpha": 1 / 8}, {"alpha": 1 / 4},
        {"alpha": 1 / 8, "epsilon": 0.01})
BENCHMARKS = POLICIES.tagged("figure7")
LINE_STYLES = (":", "--", "-.", "-")      # one per benchmark line, in BENCHMARKS order


@dataclasses.dataclass(frozen=True)
class Figure7Config(Config):
  """The main job: the five learning runs of `RUNS` and the benchmarks, in one folder."""

  hours: float = option(15.0, "simulated hours per run", positive=True)
  seed: int = seed_option()
  out: str = option("results/figure7", "the results folder", path="folder")
  processes: int = option(5, "worker processes", positive=True)
  bench_episodes: int = option(500, "episodes per benchmark policy", positive=True)
  greedy_episodes: int = option(300, "greedy episodes of each run's final policy", positive=True)
  window: int = option(500, "episodes in the plotted moving average", positive=True)

  def check(self) -> None:
    super().check()
    learning.check_hours(self.hours)

  def learn_configs(self) -> dict:
    """Each run's LearnConfig by run name, its seed derived from the run's name."""
    return {run_name(s): learning.LearnConfig(hours=self.hours, vision="full", **s,
                                              seed=seeding.derive(self.seed, run_name(s)))
            for s in RUNS}


def run_name(settings: dict) -> str:
  name = f"alpha_1_{round(1 / settings['alpha'])}"
  return name + (f"_eps_{settings['epsilon']:g}" if settings.get("epsilon") else "")


def _learn(job):
  config, out, greedy_episodes, queue = job
  progress = _QueueProgress(queue)
  result = learning.run(config, out, resume=(pathlib.Path(out) / "checkpoint.npz").exists(),
                        progress=progress)     # an interrupted job picks up where it stopped
  result["greedy"] = learning.evaluate(out, greedy_episodes, seeding.derive(config.seed, "greedy"),
                                       out=pathlib.Path(out) / "greedy")
  return result


def _benchmark(job):
  name, episodes, seed, task, queue = job
  ends = benchmarks.evaluate(name, episodes, seed, **task)
  queue.put(("bench", episodes))
  return name, benchmarks.summarize(ends)


class _QueueProgress:
  """Sends a worker's progress (simulated hours) to the parent's bar."""

  def __init__(self, queue):
    self.queue = queue

  def update(self, hours):
    self.queue.put(("hours", hours))


def plot(results: dict, bench: dict, path, window: int) -> None:
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  fig, ax = plt.subplots(figsize=(7.5, 4.8))
  for name, r in results.items():
    rows = learning.read_curve(pathlib.Path(r["folder"]) / "curve.csv")
    c = r["config"]
    label = f"α = 1/{round(1 / c['alpha'])}" + (f", {c['epsilon']:.0%} random" if c["epsilon"] else "")
    learning.plot_average(ax, rows, window, label)
  for (name, b), style in zip(bench.items(), LINE_STYLES):
    ax.axhline(b["mean_s"], color="grey", linestyle=style, linewidth=1,
               label=f"{POLICIES.label(name)} ({b['mean_s']:.1f} s)")
  ax.set_title("Learning curves (Figure 7): Q-learning, full vision, 3v2 on 20 m", fontsize=10)
  ax.legend(fontsize=7, loc="lower right", ncol=2)
  ax.set_ylim(bottom=0)
  fig.tight_layout()
  atomic.save_figure(fig, path, dpi=150)
  plt.close(fig)


def run(config: Figure7Config, progress=None) -> dict:
  """Runs the five learning runs and the benchmarks; writes `config.out`; returns its summary.

  Runs already in the folder are resumed (more hours extend them); the folder is locked
  while this runs.
  """
  config.check()
  with runs.locked(config.out):
    return _run(config, progress)


def _run(config: Figure7Config, progress) -> dict:
  out, learn_runs = pathlib.Path(config.out), config.learn_configs()
  for name, run_config in learn_runs.items():
    run_config.check()
    checkpoint = out / name / "checkpoint.npz"
    if checkpoint.exists():
      saved = learning.load_checkpoint(checkpoint)
      try:
        learning.check_resumable(learning.config_from_checkpoint(saved), int(saved["cycles"]),
                                 run_config)
      except ValueError as e:
        raise ValueError(f"{out / name} holds a run with other settings ({e}); remove it or "
                         "choose another --out") from None
  task = next(iter(learn_runs.values())).task()
  with multiprocessing.Manager() as manager:
    queue = manager.Queue()
    with multiprocessing.get_context("fork").Pool(config.processes) as pool:
      learn_jobs = pool.map_async(_learn, [(c, out / name, config.greedy_episodes, queue)
                                           for name, c in learn_runs.items()])
      bench_jobs = pool.map_async(_benchmark, [(b, config.bench_episodes, config.seed, task, queue)
                                               for b in BENCHMARKS])
      while not (learn_jobs.ready() and bench_jobs.ready()):
        try:
          kind, amount = queue.get(timeout=0.5)
        except Exception:       # queue.Empty: nothing to report this half second
          continue
        if progress is not None and kind == "hours":
          progress.update(amount)
      learned = dict(zip(learn_runs, learn_jobs.get()))
      bench = dict(bench_jobs.get())
  for name, r in learned.items():
    r["folder"] = str(out / name)
  plot(learned, bench, out / "learning_curve.png", config.window)
  hand = bench["hand"]["mean_s"]
  result = {"hours_per_run": config.hours, "benchmarks": bench,
            "runs": {name: {"alpha": r["config"]["alpha"], "epsilon": r["config"]["epsilon"],
                            "seed": r["config"]["seed"],
                            "final_mean_s": r["final_mean_s"],
                            "first_500_mean_s": r["first_500_mean_s"],
                            "greedy_mean_s": r["greedy"]["mean_s"],
                            "greedy_ci95_s": r["greedy"]["ci95_s"],
                            "final_over_hand": r["final_mean_s"] / hand,
                            "hold_fraction": r["hold_fraction"], "wall_s": r["wall_s"],
                            "cycles_per_s": r["cycles_per_s"], "folder": r["folder"]}
                     for name, r in learned.items()}}
  atomic.write_json(out / "summary.json", result)
  return result


def table(result: dict) -> str:
  """A plain-text table of the runs against the hand-coded benchmark."""
  hand = result["benchmarks"]["hand"]["mean_s"]
  lines = ["benchmarks: " + ", ".join(f"{POLICIES.label(k)} {v['mean_s']:.2f} s"
                                        for k, v in result["benchmarks"].items()),
           f"{'run':22s} {'first 500':>9s} {'final':>7s} {'greedy':>14s} {'x hand':>7s} {'hold':>5s}"]
  for name, r in result["runs"].items():
    lines.append(f"{name:22s} {r['first_500_mean_s']:9.2f} {r['final_mean_s']:7.2f} "
                 f"{r['greedy_mean_s']:7.2f} ± {r['greedy_ci95_s']:4.2f} "
                 f"{r['final_mean_s'] / hand:7.2f} {r['hold_fraction']:5.0%}")
  return "\n".join(lines)
