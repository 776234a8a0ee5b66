"""The paper's Figure 7: five learning runs in parallel, against the benchmark policies.

Four learning rates around the paper's best and one run at 1/8 with 1% forced random
actions, all with full 360° noise-free vision (Section 6).  The benchmarks (Always
Hold, Random, Hand-coded) are estimated separately in the same setting, and each run's
final policy is evaluated greedily.  Everything goes into one results folder.
"""

import multiprocessing
import pathlib

from keepaway_mj import atomic
from keepaway_mj.experiments import benchmarks, learning

RUNS = ({"alpha": 1 / 32}, {"alpha": 1 / 16}, {"alpha": 1 / 8}, {"alpha": 1 / 4},
        {"alpha": 1 / 8, "epsilon": 0.01})
BENCHMARKS = ("hold", "random", "hand")
GREEDY_EPISODES = 300       # greedy evaluation of each run's final policy


def run_name(settings: dict) -> str:
  name = f"alpha_1_{round(1 / settings['alpha'])}"
  return name + (f"_eps_{settings['epsilon']:g}" if settings.get("epsilon") else "")


def _learn(job):
  config, out, queue = job
  progress = _QueueProgress(queue)
  result = learning.run(config, out, resume=(pathlib.Path(out) / "checkpoint.npz").exists(),
                        progress=progress)     # an interrupted job picks up where it stopped
  result["greedy"] = learning.evaluate(out, GREEDY_EPISODES, seed=config.seed + 7,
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
  styles = {"hand": ":", "random": "--", "hold": "-."}
  for name, b in bench.items():
    ax.axhline(b["mean_s"], color="grey", linestyle=styles.get(name, "-"), linewidth=1,
               label=f"{benchmarks.LABELS[name]} ({b['mean_s']:.1f} s)")
  ax.set_title("Learning curves (Figure 7): Q-learning, full vision, 3v2 on 20 m", fontsize=10)
  ax.legend(fontsize=7, loc="lower right", ncol=2)
  ax.set_ylim(bottom=0)
  fig.tight_layout()
  atomic.save_figure(fig, path, dpi=150)
  plt.close(fig)


def run(out="results/figure7", hours: float = 15.0, seed: int = 0, processes: int = 5,
        bench_episodes: int = 500, progress=None, **overrides) -> dict:
  """Runs the five learning runs and the benchmarks; writes `out`; returns its summary."""
  out = pathlib.Path(out)
  configs = {}
  for i, settings in enumerate(RUNS):
    config = learning.LearnConfig(hours=hours, seed=seed + 100 * i, vision="full",
                                  **{**overrides, **settings})
    config.check()
    configs[run_name(settings)] = config
  for name, config in configs.items():
    checkpoint = out / name / "checkpoint.npz"
    if checkpoint.exists() and learning.config_from_checkpoint(
        learning.load_checkpoint(checkpoint)) != config:
      raise ValueError(f"{out / name} holds a run with other settings; remove it or choose "
                       "another --out")
  task = next(iter(configs.values())).task()
  with multiprocessing.Manager() as manager:
    queue = manager.Queue()
    with multiprocessing.get_context("fork").Pool(processes) as pool:
      learn_jobs = pool.map_async(_learn, [(c, out / name, queue) for name, c in configs.items()])
      bench_jobs = pool.map_async(_benchmark, [(b, bench_episodes, seed, task, queue)
                                               for b in BENCHMARKS])
      while not (learn_jobs.ready() and bench_jobs.ready()):
        try:
          kind, amount = queue.get(timeout=0.5)
        except Exception:       # queue.Empty: nothing to report this half second
          continue
        if progress is not None and kind == "hours":
          progress.update(amount)
      learned = dict(zip(configs, learn_jobs.get()))
      bench = dict(bench_jobs.get())
  for name, r in learned.items():
    r["folder"] = str(out / name)
  plot(learned, bench, out / "learning_curve.png", window=500)
  hand = bench["hand"]["mean_s"]
  result = {"hours_per_run": hours, "benchmarks": bench,
            "runs": {name: {"alpha": r["config"]["alpha"], "epsilon": r["config"]["epsilon"],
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
  lines = [f"benchmarks: " + ", ".join(f"{benchmarks.LABELS[k]} {v['mean_s']:.2f} s"
                                        for k, v in result["benchmarks"].items()),
           f"{'run':22s} {'first 500':>9s} {'final':>7s} {'greedy':>14s} {'x hand':>7s} {'hold':>5s}"]
  for name, r in result["runs"].items():
    lines.append(f"{name:22s} {r['first_500_mean_s']:9.2f} {r['final_mean_s']:7.2f} "
                 f"{r['greedy_mean_s']:7.2f} ± {r['greedy_ci95_s']:4.2f} "
                 f"{r['final_mean_s'] / hand:7.2f} {r['hold_fraction']:5.0%}")
  return "\n".join(lines)
