"""Policy evaluation (Section 5): learn V^π of the hand-coded policy from the coach's records.

The forwards play the hand-coded policy (by default with limited vision and noise, the
paper's Section 5 setting).  At every decision step the coach records the state
variables from the true state, with the episode and the cycle; when the episode ends it
attaches the empirical return −γ^(T−t−1) (t the decision's cycle, T the episode's length
in cycles).  Monte Carlo and TD(0) then learn V^π over tiles on the first part of the
data and are judged on the rest.
"""

import csv
import dataclasses
import io
import json
import multiprocessing
import pathlib
import time

import numpy as np

from keepaway_mj import atomic, seeding
from keepaway_mj.configs import Config, option, seed_option
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.state_variables import state_variables
from keepaway_mj.experiments import figures
from keepaway_mj.learning import tilings
from keepaway_mj.learning.value import ValueFunction
from keepaway_mj.play.game import Game
from keepaway_mj.play.runner import Recorder, Runner
from keepaway_mj.tasks.vision import VISIONS
from keepaway_mj.tilecoding import TileCoder

BOOTSTRAP = 1000
# The smallest training and test sets: below these an error s.d. over tiles and a bootstrap
# over test episodes mean nothing (an episode has about 13 decision steps).
MIN_STEPS = 1000
MIN_TEST_EPISODES = 30
# Process k numbers its episodes from k × this, so episode numbers stay unique.
EPISODES_PER_PROCESS = 10 ** 7


@dataclasses.dataclass(frozen=True)
class EvalConfig(Config):
  """Every setting of a policy-evaluation run."""

  decision_steps: int = option(1_100_000, f"decision steps to record (at least {2 * MIN_STEPS})",
                               positive=True)
  test_steps: int = option(100_000, f"of those, the last ones held out for testing (at least "
                           f"{MIN_STEPS}, leaving at least {MIN_STEPS} to train on)", positive=True)
  gamma: float = option(0.9, "discount per cycle of the returns, in (0, 1]")
  seed: int = seed_option()
  vision: str = option("limited", "what the players see (the paper's Section 5: limited)",
                       choices=tuple(VISIONS))
  processes: int = option(2, "collecting processes", positive=True)
  alpha_mc: float = option(0.1, "Monte Carlo's step size, in (0, 1]")
  passes_mc: int = option(3, "Monte Carlo's passes over the training data", positive=True)
  alpha_td: float = option(0.1, "TD(0)'s step size, in (0, 1]")
  passes_td: int = option(3, "TD(0)'s passes over the training data", positive=True)
  out: str = option("results/policy_eval", "the results folder", path="folder")

  def check(self) -> None:
    super().check()
    if self.decision_steps < 2 * MIN_STEPS:
      raise ValueError(f"decision_steps must be at least {2 * MIN_STEPS} ({MIN_STEPS} to train, "
                       f"{MIN_STEPS} to test), got {self.decision_steps!r}")
    if not MIN_STEPS <= self.test_steps <= self.decision_steps - MIN_STEPS:
      raise ValueError(f"test_steps must be at least {MIN_STEPS} and leave at least {MIN_STEPS} "
                       f"of decision_steps to train on, got {self.test_steps!r}")
    for name in ("gamma", "alpha_mc", "alpha_td"):
      if not 0 < getattr(self, name) <= 1:
        raise ValueError(f"{name} must be in (0, 1], got {getattr(self, name)!r}")


def attach_returns(cycles, length: int, gamma: float) -> np.ndarray:
  """−γ^(T−t−1) for decisions at `cycles` t of an episode of `length` T cycles."""
  return -(gamma ** (length - np.asarray(cycles) - 1.0))


class DecisionRecords(Recorder):
  """The coach's records: true-state variables at every decision step, then the returns."""

  def __init__(self, gamma: float, episode_offset: int = 0, progress=None):
    self.gamma, self.offset, self.progress = gamma, episode_offset, progress
    self.states, self.episodes, self.cycles, self.returns, self._open = [], [], [], [], []

  def on_decision(self, runner, decision):
    truth, _ = state_variables(runner.env.physics.positions(), decision.forward + 1,
                               runner.team.keepers)
    self._open.append((truth, decision.cycle))

  def on_episode_end(self, runner, end):
    if self._open:
      cycles = np.array([c for _, c in self._open])
      self.states.extend(s for s, _ in self._open)
      self.cycles.extend(cycles)
      self.episodes.extend([self.offset + end.episode] * len(cycles))
      self.returns.extend(attach_returns(cycles, end.cycles, self.gamma))
      if self.progress is not None:
        self.progress(len(cycles))
    self._open = []

  def arrays(self) -> dict:
    return {"states": np.array(self.states), "episode": np.array(self.episodes, np.int64),
            "cycle": np.array(self.cycles, np.int64), "returns": np.array(self.returns)}


def collect(steps: int, seed: int, gamma: float, vision: str, episode_offset=0, progress=None):
  """Plays the hand-coded policy until `steps` decision steps are recorded (whole episodes)."""
  game = Game(vision=vision)
  env = game.task(seed)
  team = game.team(policies.make("hand", game.keepers, game.takers))
  records = DecisionRecords(gamma, episode_offset, progress)
  runner = Runner(env, team, [records])
  while len(records.returns) < steps:
    runner.run_episode()
  return records.arrays()


def _collect_job(job):
  steps, seed, gamma, vision, offset, queue = job
  return collect(steps, seed, gamma, vision, offset, lambda n: queue.put(n))


def collect_parallel(config: EvalConfig, progress=None) -> dict:
  """Collection in `processes` processes with derived seeds, concatenated in process order."""
  share = -(-config.decision_steps // config.processes)
  with multiprocessing.Manager() as manager:
    queue = manager.Queue()
    jobs = [(share, seeding.derive(config.seed, "collect", k), config.gamma, config.vision,
             k * EPISODES_PER_PROCESS, queue) for k in range(config.processes)]
    with multiprocessing.get_context("fork").Pool(config.processes) as pool:
      result = pool.map_async(_collect_job, jobs)
      while not result.ready():
        try:
          n = queue.get(timeout=0.5)
        except Exception:       # queue.Empty
          continue
        if progress is not None:
          progress.update(n)
      parts = result.get()
  return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def split(data: dict, test_steps: int):
  """(train, test): the test part is the last whole episodes holding about `test_steps` steps."""
  cut = len(data["returns"]) - test_steps
  episode = data["episode"][cut]
  cut = int(np.searchsorted(data["episode"], episode, side="left")) if np.all(
      np.diff(data["episode"]) >= 0) else cut
  take = lambda lo, hi: {k: v[lo:hi] for k, v in data.items()}
  return take(0, cut), take(cut, len(data["returns"]))


def rms(error) -> float:
  return float(np.sqrt(np.mean(np.square(error))))


def bootstrap(test, predictions: dict, constant, seed: int) -> dict:
  """Bootstrap over test episodes: reduction intervals and the MC-vs-TD paired p-value."""
  rng = np.random.default_rng(seed)
  _, index = np.unique(test["episode"], return_inverse=True)
  n = index.max() + 1
  sq = {k: np.bincount(index, (p - test["returns"]) ** 2, n) for k, p in predictions.items()}
  sq["constant"] = np.bincount(index, (constant - test["returns"]) ** 2, n)
  count = np.bincount(index, minlength=n)
  draws = {k: [] for k in sq}
  for _ in range(BOOTSTRAP):
    pick = rng.integers(n, size=n)
    total = count[pick].sum()
    for k in sq:
      draws[k].append(np.sqrt(sq[k][pick].sum() / total))
  draws = {k: np.array(v) for k, v in draws.items()}
  out = {}
  for k in predictions:
    reduction = 100 * (1 - draws[k] / draws["constant"])
    out[f"{k}_reduction_ci95"] = [float(np.percentile(reduction, 2.5)),
                                  float(np.percentile(reduction, 97.5))]
  diff = draws["mc"] - draws["td"]
  out["mc_vs_td_p"] = float(min(1.0, 2 * min((diff <= 0).mean(), (diff >= 0).mean())))
  return out


def single_variable_tilings(keepers=3, takers=2) -> TileCoder:
  """The 13 one-variable tilings of the "2001" preset, without the joint one."""
  full = tilings.preset("2001", keepers, takers)
  return TileCoder(full.groups[:-1], full.n_variables, full.memory)


def plot_figure5(returns, estimates, path, title) -> None:
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  fig, ax = plt.subplots(figsize=(5.5, 4.6))
  h = ax.hist2d(estimates, returns, bins=[60, 40], range=[[-1.05, 0.05], [-1.05, 0.05]],
                cmap="viridis", norm=matplotlib.colors.LogNorm())
  fig.colorbar(h[3], ax=ax, label="decision steps")
  ax.plot([-1, 0], [-1, 0], color="red", linewidth=0.8, linestyle="--",
          label="estimate = return")
  ax.legend(loc="upper left", fontsize=8)
  ax.set_xlabel("estimated value V(s)")
  ax.set_ylabel("empirical return −γ^(T−t−1)")
  ax.set_title(title, fontsize=9)
  figures.save(fig, path)
  plt.close(fig)


def analyse(data: dict, config: EvalConfig) -> tuple[dict, list, dict, dict]:
  """Fits MC and TD(0), compares them and the tilings.

  Returns:
    (summary, table rows, the test set, the test predictions by method "mc" and "td").
  """
  train, test = split(data, config.test_steps)
  test_episodes = len(np.unique(test["episode"]))
  if len(train["returns"]) < MIN_STEPS or test_episodes < MIN_TEST_EPISODES:
    raise ValueError(f"too little data: {len(train['returns'])} training steps (at least "
                     f"{MIN_STEPS}) and {test_episodes} test episodes (at least "
                     f"{MIN_TEST_EPISODES}); record more decision steps or test steps")
  constant = float(test["returns"].mean())
  constant_std = rms(test["returns"] - constant)
  rows = [("constant (test mean)", "-", constant_std, 0.0)]
  predictions, timings = {}, {}
  coders = {"2001 (14 tilings)": tilings.preset("2001"), "13 single-variable": single_variable_tilings(),
            "2005 (13 x 32)": tilings.preset("2005")}
  for name, coder in coders.items():
    start = time.perf_counter()
    mc = ValueFunction(coder).fit_mc(train["states"], train["returns"], config.alpha_mc,
                                     config.passes_mc, seeding.derive(config.seed, "mc"))
    p = mc.predict(test["states"])
    timings[f"mc {name}"] = time.perf_counter() - start
    rows.append(("Monte Carlo", name, rms(p - test["returns"]), 0.0))
    if name.startswith("2001"):
      predictions["mc"] = p
      start = time.perf_counter()
      td = ValueFunction(coder).fit_td(train["states"], train["returns"], train["cycle"],
                                       train["episode"], config.gamma, config.alpha_td,
                                       config.passes_td)
      predictions["td"] = td.predict(test["states"])
      timings[f"td {name}"] = time.perf_counter() - start
      rows.append(("TD(0)", name, rms(predictions["td"] - test["returns"]), 0.0))
  rows = [(m, t, e, 100 * (1 - e / constant_std)) for m, t, e, _ in rows]
  mc_std, td_std = rms(predictions["mc"] - test["returns"]), rms(predictions["td"] - test["returns"])
  summary = {"decision_steps": int(len(data["returns"])), "train_steps": int(len(train["returns"])),
             "test_steps": int(len(test["returns"])),
             "test_episodes": int(len(np.unique(test["episode"]))),
             "constant_std": constant_std, "mc_std": mc_std, "td_std": td_std,
             "mc_reduction_pct": 100 * (1 - mc_std / constant_std),
             "td_reduction_pct": 100 * (1 - td_std / constant_std),
             **bootstrap(test, predictions, constant, seeding.derive(config.seed, "bootstrap")),
             "tilings": {f"{m} {t}": {"std": e, "reduction_pct": r} for m, t, e, r in rows[1:]},
             "learning_s": {k: round(v, 2) for k, v in timings.items()},
             "error_measure": "root mean square of (prediction − return) on the test set",
             "config": dataclasses.asdict(config)}
  return summary, rows, test, predictions


COLLECTION_KEYS = ("decision_steps", "gamma", "seed", "vision", "processes")


def format_p(p: float) -> str:
  """A bootstrap p-value as text: "p < 0.001" below what the resamples can resolve."""
  if p < 1 / BOOTSTRAP:
    return f"p < {1 / BOOTSTRAP:g}"
  return f"p = {p:.3f}" if p < 0.01 else f"p = {p:.2f}"


def load_dataset(path, width: int | None = None) -> dict:
  """A dataset written by `run` (`width` state variables each, if given), or ValueError
  saying why it cannot be read."""
  try:
    with np.load(path, allow_pickle=False) as f:
      data = {k: f[k] for k in ("states", "episode", "cycle", "returns")}
  except Exception as e:    # a missing key, a damaged zip, a truncated file
    raise ValueError(f"dataset {path} is unreadable: {e}") from None
  n = len(data["returns"])
  if any(len(v) != n for v in data.values()) or data["states"].ndim != 2:
    raise ValueError(f"dataset {path} has arrays of mismatched lengths")
  if width is not None and data["states"].shape[1] != width:
    raise ValueError(f"dataset {path} has {data['states'].shape[1]} state variables per step, "
                     f"3v2 has {width}; delete it to collect again")
  return data


def run(config: EvalConfig, progress=None) -> dict:
  """Collects the data (or reuses the dataset.npz collected with the same settings), learns,
  and writes dataset.npz, table.csv, summary.json and figure5.png to `config.out`."""
  config.check()
  out = pathlib.Path(config.out)
  start = time.perf_counter()
  wanted = {k: getattr(config, k) for k in COLLECTION_KEYS}
  previous = out / "collection.json"
  if (out / "dataset.npz").exists() and previous.exists() and json.loads(
      previous.read_text()) == wanted:
    data = load_dataset(out / "dataset.npz", tilings.preset("2001").n_variables)
    if progress is not None:
      progress.update(len(data["returns"]))
  else:
    data = collect_parallel(config, progress)
    with atomic.replacing(out / "dataset.npz", "wb") as f:
      np.savez_compressed(f, **data)
    atomic.write_json(previous, wanted)
  collection_s = time.perf_counter() - start
  summary, rows, test, predictions = analyse(data, config)
  summary["collection_s"] = round(collection_s, 1)
  text = io.StringIO()
  writer = csv.writer(text, lineterminator="\n")
  writer.writerow(("method", "tilings", "std_of_error", "reduction_pct"))
  writer.writerows((m, t, f"{e:.4f}", f"{r:.2f}") for m, t, e, r in rows)
  atomic.write_text(out / "table.csv", text.getvalue())
  atomic.write_json(out / "summary.json", summary)
  plot_figure5(test["returns"], predictions["mc"], out / "figure5.png",
               f"Figure 5: test set, Monte Carlo with 14 tilings, γ = {config.gamma:g}\n"
               f"error s.d. {summary['mc_std']:.3f} vs {summary['constant_std']:.3f} for the best "
               f"constant ({summary['mc_reduction_pct']:.1f}% less)")
  return summary
