"""Policy learning (Section 6): one learning run, its checkpoints, and greedy evaluation.

A run is a pure function of its configuration, seed included.  It writes into one
folder: `config.json`, `curve.csv` (one row per episode), `checkpoint.npz` (weights,
learner and RNG state, no pickle), `summary.json` and `learning_curve.png`.  The
curve and then the checkpoint are rewritten, each atomically, every few minutes and at
the end, always between episodes; the checkpoint holds the run's identity and the
curve's checksum, so `resume` continues exactly where the checkpoint left off, refuses
a curve or checkpoint of another run, and the finished curve is identical to an
uninterrupted run's.
"""

import csv
import dataclasses
import hashlib
import io
import json
import pathlib
import time

import numpy as np

from keepaway_mj import atomic, kernels, params, seeding, tasks
from keepaway_mj.configs import Config, TaskConfig, option, seed_option
from keepaway_mj.experiments.benchmarks import summarize
from keepaway_mj.experiments import runs
from keepaway_mj.experiments.recorders import Durations
from keepaway_mj.experiments.runner import Recorder, Runner
from keepaway_mj.learning import LEARNERS, OPTIONS as LEARNER_OPTIONS
from keepaway_mj.learning import defaults as learner_defaults
from keepaway_mj.learning import tilings as tiling_presets
from keepaway_mj.learning.q_learning import COUNTERS

CHECKPOINT_VERSION = 3      # 3: the run's identity and its curve's checksum
READABLE_VERSIONS = (2, 3)  # 2 (the server game) can be evaluated, not resumed
# The settings a resume may change: more hours extend a run; checkpoints' spacing is wall time.
RESUMABLE = ("hours", "checkpoint_minutes")
CURVE_FIELDS = ("episode", "sim_hours", "duration_s", "end_reason")
CYCLES_PER_HOUR = round(3600 / params.TIMING.cycle_s)


@dataclasses.dataclass(frozen=True)
class LearnConfig(TaskConfig):
  """Every setting of a learning run.

  Of `LEARNER_OPTIONS`, those left at None take the chosen learner's defaults (its
  constructor's) when the config is made; one the learner does not take stays None.
  """

  hours: float = option(15.0, "simulated hours of play", positive=True)
  learner: str = option("q", "the learner", choices=LEARNERS)
  alpha: float | None = option(None, "step size per update, shared across the active tiles")
  gamma: float | None = option(None, "discount per cycle")
  epsilon: float | None = option(None, "fraction of forced random actions")
  lam: float | None = option(None, "Sarsa's λ (trace decay)")
  counter: str | None = option(None, "Q-learning's decision counter: every cycle or the paper's",
                               choices=COUNTERS)
  tilings: str = option("2001", "the tile coding preset", choices=tiling_presets.PRESETS)
  memory: int = option(tiling_presets.DEFAULT_MEMORY, "hashed tiles per action", positive=True)
  checkpoint_minutes: float = option(2.0, "wall minutes between checkpoints", positive=True)
  window: int = option(1000, "episodes in the final mean and the plotted average",
                       positive=True)

  def __post_init__(self):
    if self.learner in LEARNERS:
      for name, default in learner_defaults(LEARNERS[self.learner]).items():
        if getattr(self, name) is None:
          object.__setattr__(self, name, default)

  def check(self) -> None:
    """Raises ValueError naming the first bad value (the task and the learner check theirs)."""
    super().check()
    takes = learner_defaults(LEARNERS[self.learner])
    for name in LEARNER_OPTIONS:
      if name not in takes and getattr(self, name) is not None:
        raise ValueError(f"{name} does not apply to the {self.learner!r} learner")
    check_hours(self.hours)
    make_learner(self)      # the learner checks its own settings


def check_hours(hours) -> None:
  """A run must last at least one cycle (it then plays at least one episode)."""
  if round(hours * CYCLES_PER_HOUR) < 1:
    raise ValueError(f"hours must be at least one cycle ({1 / CYCLES_PER_HOUR:.3g} h), "
                     f"got {hours!r}")


def make_learner(config: LearnConfig, learn: bool = True):
  """The configured learner, over the configured tile coder."""
  coder = tiling_presets.preset(config.tilings, config.keepers, config.takers, config.memory)
  learner = LEARNERS[config.learner]
  settings = {name: getattr(config, name) for name in learner_defaults(learner)}
  return learner(config.keepers, coder, seed=seeding.derive(config.seed, "learner"), learn=learn,
                 **settings)


class Curve(Recorder):
  """One row per episode: episode, simulated hours at its end, duration, end reason."""

  def __init__(self, rows=None):
    self.rows = list(rows or [])

  def on_episode_end(self, runner, end):
    self.rows.append((end.episode, round(end.end_cycle / CYCLES_PER_HOUR, 6),
                      round(end.duration_s, 1), end.reason))

  def csv(self) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CURVE_FIELDS)
    writer.writerows(self.rows)
    return out.getvalue()


def read_curve(path) -> list:
  try:
    with open(path, newline="") as f:
      return parse_curve(f.read(), path)
  except FileNotFoundError:
    raise ValueError(f"{path} is missing") from None


def parse_curve(text: str, path="curve.csv") -> list:
  rows = list(csv.reader(io.StringIO(text)))
  if not rows or tuple(rows[0]) != CURVE_FIELDS:
    raise ValueError(f"{path} is not a learning curve (header {rows[:1]})")
  try:
    return [(int(e), float(h), float(d), r) for e, h, d, r in rows[1:]]
  except ValueError:
    raise ValueError(f"{path} has a malformed row") from None


def digest(text: str) -> str:
  """A curve's checksum, kept in the checkpoint to recognise the curve it goes with."""
  return hashlib.sha256(text.encode()).hexdigest()


def run_identity(config: LearnConfig) -> str:
  """What makes a run this run: its config's hash, without the settings a resume may change."""
  fields = {k: v for k, v in dataclasses.asdict(config).items() if k not in RESUMABLE}
  return digest(json.dumps(fields, sort_keys=True))[:16]


def differences(a: LearnConfig, b: LearnConfig) -> list:
  """'name a → b' for each setting apart from `RESUMABLE` in which two run configs differ."""
  a, b = dataclasses.asdict(a), dataclasses.asdict(b)
  return [f"{k} {a[k]!r} → {b[k]!r}" for k in a if k not in RESUMABLE and a[k] != b[k]]


def check_resumable(saved_config: LearnConfig, saved_cycles: int, config: LearnConfig) -> None:
  """ValueError unless `config` continues the saved run: the same run, hours not below its own."""
  changed = differences(saved_config, config)
  if changed:
    raise ValueError("resuming continues the run as it was set up; these settings would change "
                     f"it: {', '.join(changed)} (only hours and checkpoint_minutes may change)")
  trained = saved_cycles / CYCLES_PER_HOUR
  if config.hours != saved_config.hours and round(config.hours * CYCLES_PER_HOUR) < saved_cycles:
    raise ValueError(f"the run has already trained {trained:.4g} simulated hours; hours must be "
                     f"at least that, got {config.hours!r}")


def save_checkpoint(path, config, learner, env, runner, wall_s, curve_digest: str) -> None:
  arrays = dict(learner.state())
  arrays.update(version=np.array(CHECKPOINT_VERSION), config=np.array(json.dumps(
      dataclasses.asdict(config))), learner_kind=np.array(config.learner),
      run_id=np.array(run_identity(config)), curve_sha256=np.array(curve_digest),
      task_random=np.array(json.dumps(env.task.random.bit_generator.state)),
      # The coach carries the players' headings and necks over to the next episode.
      headings=env.task._headings.copy(), necks=env.task._necks.copy(),
      episodes=np.array(runner.episode), cycles=np.array(runner.total_cycles),
      wall_s=np.array(wall_s))
  with atomic.replacing(path, "wb") as f:
    np.savez_compressed(f, **arrays)


# Each array a checkpoint needs: its kind (numpy's dtype.kind letters) and dimensions.
CHECKPOINT_ARRAYS = {"version": ("iu", 0), "config": ("U", 0), "learner_kind": ("U", 0),
                     "weights": ("f", 3), "action_counts": ("iu", 1), "learner_random": ("U", 0),
                     "task_random": ("U", 0), "headings": ("f", 1), "necks": ("f", 1),
                     "episodes": ("iu", 0), "cycles": ("iu", 0), "wall_s": ("fiu", 0)}
IDENTITY_ARRAYS = {"run_id": ("U", 0), "curve_sha256": ("U", 0)}     # from version 3


def load_checkpoint(path) -> dict:
  """The checkpoint's arrays, or ValueError saying why it cannot be used."""
  path = pathlib.Path(path)
  try:
    with np.load(path, allow_pickle=False) as data:
      saved = {k: data[k] for k in data.files}
  except FileNotFoundError:
    raise ValueError(f"no checkpoint at {path}") from None
  except Exception as e:    # zipfile, zlib and numpy raise many kinds for a damaged file
    raise ValueError(f"checkpoint {path} is corrupt or truncated: {e}") from None
  missing = set(CHECKPOINT_ARRAYS) - set(saved)
  if missing:
    raise ValueError(f"checkpoint {path} lacks {sorted(missing)}")
  version = saved["version"]
  if version.dtype.kind not in "iu" or version.ndim or int(version) not in READABLE_VERSIONS:
    raise ValueError(f"checkpoint {path} has version {version}, this keepaway-mj reads "
                     f"{', '.join(map(str, READABLE_VERSIONS))}")
  wanted = dict(CHECKPOINT_ARRAYS, **(IDENTITY_ARRAYS if int(version) >= 3 else {}))
  for key, (kinds, ndim) in wanted.items():
    a = saved.get(key)
    if a is None:
      raise ValueError(f"checkpoint {path} lacks {key!r}")
    if a.dtype.kind not in kinds or a.ndim != ndim:
      raise ValueError(f"checkpoint {path} is damaged: {key!r} is a {a.ndim}-d {a.dtype} array")
  for key in ("config", "learner_random", "task_random"):
    try:
      json.loads(str(saved[key]))
    except ValueError:
      raise ValueError(f"checkpoint {path} is damaged: {key!r} is not JSON") from None
  if min(int(saved["episodes"]), int(saved["cycles"])) < 0:
    raise ValueError(f"checkpoint {path} is damaged: negative counts")
  if not np.isfinite(saved["weights"]).all():
    raise ValueError(f"checkpoint {path} is damaged: its weights are not finite (NaN or inf)")
  config_from_checkpoint(saved, path)
  return saved


def config_from_checkpoint(saved, path="the checkpoint") -> LearnConfig:
  try:
    config = LearnConfig(**json.loads(str(saved["config"])))
    config.check()
  except (TypeError, ValueError) as e:
    raise ValueError(f"{path} holds no valid run config: {e}") from None
  return config


def rerun_views(recording, config: LearnConfig, every: int, curve: bool = True) -> list:
  """The rerun recorders of a learning run: every `every`-th episode's play, and the curve."""
  from keepaway_mj.views.rerun_view import LearningCurveView, RerunView
  views = [RerunView(recording, config.keepers, config.takers, config.region, config.vision,
                     every)]
  return views + [LearningCurveView(recording)] if curve else views


def plot_curve(curve_rows, path, window: int, title: str) -> None:
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  fig, ax = plt.subplots(figsize=(6.5, 4))
  plot_average(ax, curve_rows, window, None)
  ax.set_title(title, fontsize=9)
  fig.tight_layout()
  atomic.save_figure(fig, path, dpi=150)
  plt.close(fig)


def moving_average(curve_rows, window: int):
  """(hours, means): the mean duration of every `window` consecutive episodes (window ≥ 1,
  at most the curve's length), at the simulated hours of the last of them."""
  hours = np.array([r[1] for r in curve_rows])
  durations = np.array([r[2] for r in curve_rows])
  return hours[window - 1:], np.convolve(durations, np.ones(window) / window, mode="valid")


def plot_average(ax, curve_rows, window: int, label) -> None:
  """Mean episode length over the last `window` episodes, against simulated hours."""
  w = max(1, min(window, len(curve_rows) // 5 or 1))
  ax.plot(*moving_average(curve_rows, w), label=label, linewidth=1.2)
  ax.set_xlabel("training time (simulated hours)")
  ax.set_ylabel(f"episode length (s), mean of {w} episodes")


def summary(config, curve_rows, learner, wall_s, cycles_per_s, compile_s) -> dict:
  """summary.json: `cycles_per_s` (and the real-time factor) count play alone; `compile_s`
  is the time this session spent compiling or loading the kernels."""
  durations = np.array([r[2] for r in curve_rows])
  counts = learner.action_counts
  return {"sim_hours": curve_rows[-1][1] if curve_rows else 0.0, "wall_s": round(wall_s, 2),
          "compile_s": round(compile_s, 2),
          "episodes": len(curve_rows), "final_mean_s": float(durations[-config.window:].mean()),
          "first_500_mean_s": float(durations[:500].mean()),
          "cycles_per_s": round(cycles_per_s), "real_time_factor": round(cycles_per_s / 10),
          "hold_fraction": float(counts[0] / max(counts.sum(), 1)),
          "decisions": int(counts.sum()), "config": dataclasses.asdict(config)}


def run(config: LearnConfig | None, out, resume: bool = False, progress=None,
        interrupt_after=None, checkpoint_every_episodes=None, recorders=(), stop=None) -> dict:
  """Runs (or resumes) one learning run into folder `out`; returns its summary.

  The run holds `out`'s lock throughout (a second run there refuses).  With `resume`,
  `config` None continues the checkpoint's run; a config must be that run's, and may
  raise `hours` to extend it (`check_resumable`).  `recorders` also listen to the
  runner (a rerun view, say).  `stop` (a callable, e.g. `runs.Stop`) is asked after every
  episode: when true the run checkpoints and raises `runs.Interrupted`.
  `interrupt_after` (tests) raises KeyboardInterrupt after that many episodes in this
  call; `checkpoint_every_episodes` (tests) checkpoints on an episode count too.
  """
  out = pathlib.Path(out)
  if config is not None:
    config.check()
  if resume and not (out / "checkpoint.npz").is_file():
    raise ValueError(f"no checkpoint at {out / 'checkpoint.npz'}")
  if not resume:
    runs.check_folder(out, "the run's folder")
  with runs.locked(out):
    return _run(config, out, resume, progress, interrupt_after, checkpoint_every_episodes,
                recorders, stop)


def _resume(out, config):
  """The checkpoint's arrays, the run's config and its curve rows, all checked to agree."""
  saved = load_checkpoint(out / "checkpoint.npz")
  saved_config = config_from_checkpoint(saved)
  if int(saved["version"]) < 3:
    raise ValueError(f"{out}/checkpoint.npz is from an older keepaway-mj (version "
                     f"{int(saved['version'])}): it can be evaluated but not resumed")
  if str(saved["run_id"]) != run_identity(saved_config):
    raise ValueError(f"{out}/checkpoint.npz is damaged: its config does not match its run identity")
  if (out / "config.json").is_file():
    try:
      folder_config = LearnConfig(**json.loads((out / "config.json").read_text()))
    except (TypeError, ValueError) as e:
      raise ValueError(f"{out}/config.json is not a run config: {e}") from None
    changed = differences(folder_config, saved_config)
    if changed:
      raise ValueError(f"{out}/checkpoint.npz belongs to another run than {out}/config.json; "
                       f"they differ in {', '.join(changed)}")
  if config is None:
    config = saved_config
  check_resumable(saved_config, int(saved["cycles"]), config)
  episodes = int(saved["episodes"])
  try:
    text = (out / "curve.csv").read_text()
  except FileNotFoundError:
    raise ValueError(f"{out}/curve.csv is missing; the checkpoint's {episodes} episodes need "
                     "it") from None
  lines = text.splitlines(keepends=True)
  # The curve is written before the checkpoint, so it may hold more episodes: drop them.
  kept = "".join(lines[:episodes + 1])
  rows = parse_curve(kept, out / "curve.csv")
  if len(rows) != episodes:
    raise ValueError(f"{out}/curve.csv has {len(rows)} episodes, the checkpoint {episodes}")
  if digest(kept) != str(saved["curve_sha256"]):
    raise ValueError(f"{out}/curve.csv does not match the checkpoint: its first {episodes} "
                     "episodes were edited, or come from another run")
  return saved, config, rows


def _run(config, out, resume, progress, interrupt_after, checkpoint_every_episodes, recorders,
         stop) -> dict:
  if resume:
    saved, config, rows = _resume(out, config)
  elif (out / "checkpoint.npz").exists():
    raise ValueError(f"{out} already holds a learning run; resume it (learn --resume {out}) or "
                     "choose another folder")
  env = tasks.load(seed=config.seed, **config.task())
  learner = make_learner(config)
  runner = Runner(env, config.team(learner), list(recorders))
  curve, wall_before = Curve(), 0.0
  if resume:
    try:
      learner.load_state(saved)
      env.task.random.bit_generator.state = json.loads(str(saved["task_random"]))
      env.task._headings[:], env.task._necks[:] = saved["headings"], saved["necks"]
    except (ValueError, TypeError, KeyError) as e:
      raise ValueError(f"{out}/checkpoint.npz does not fit its run: {e}") from None
    runner.episode, runner.total_cycles = int(saved["episodes"]), int(saved["cycles"])
    curve = Curve(rows)
    wall_before = float(saved["wall_s"])
  atomic.write_json(out / "config.json", dataclasses.asdict(config))
  runner.recorders.append(curve)
  target = round(config.hours * CYCLES_PER_HOUR)
  start, compile_before = time.perf_counter(), kernels.compile_seconds()
  last_save, cycles_at_start, episodes_here = start, runner.total_cycles, 0

  def checkpoint():
    # The curve first: a kill between the two renames leaves a longer curve, which the
    # resume trims to the checkpoint's episodes; the checkpoint is the commit.
    wall = wall_before + time.perf_counter() - start
    text = curve.csv()
    atomic.write_text(out / "curve.csv", text)
    save_checkpoint(out / "checkpoint.npz", config, learner, env, runner, wall, digest(text))

  if progress is not None:
    progress.update(runner.total_cycles / CYCLES_PER_HOUR)
  while runner.total_cycles < target:
    end = runner.run_episode()
    episodes_here += 1
    if progress is not None:
      progress.update(end.cycles / CYCLES_PER_HOUR)
    now = time.perf_counter()
    if stop is not None and stop():
      checkpoint()
      raise runs.Interrupted(out, runner.episode, getattr(stop, "signal", None) or 2)
    if (now - last_save >= 60 * config.checkpoint_minutes or
        (checkpoint_every_episodes and runner.episode % checkpoint_every_episodes == 0)):
      checkpoint()
      last_save = now
    if interrupt_after is not None and episodes_here >= interrupt_after:
      raise KeyboardInterrupt(f"interrupted after {episodes_here} episodes (test)")
  checkpoint()
  wall = wall_before + time.perf_counter() - start
  compile_s = kernels.compile_seconds() - compile_before
  if runner.total_cycles > cycles_at_start:
    play_s = time.perf_counter() - start - compile_s
    rate = (runner.total_cycles - cycles_at_start) / max(play_s, 1e-9)
  else:     # resumed when already finished: keep the speed it was measured at
    rate = previous_rate(out, runner.total_cycles, wall_before)
  result = summary(config, curve.rows, learner, wall, rate, compile_s)
  atomic.write_json(out / "summary.json", result)
  plot_curve(curve.rows, out / "learning_curve.png", config.window,
             f"{config.learner}-learning, α={config.alpha:g}, ε={config.epsilon:g}, "
             f"γ={config.gamma:g}, tilings {config.tilings}, {config.vision} vision")
  return result


def previous_rate(out, cycles: int, wall_s: float) -> float:
  """The speed summary.json recorded; without it (killed before writing it), the run's average."""
  try:
    return float(json.loads((out / "summary.json").read_text())["cycles_per_s"])
  except (OSError, ValueError, KeyError, TypeError):
    return cycles / max(wall_s, 1e-9)


@dataclasses.dataclass(frozen=True)
class EvaluateConfig(Config):
  """Greedy play of a saved policy, as the `evaluate` command runs it."""

  checkpoint: str = option(dataclasses.MISSING, "a learn run's folder", metavar="DIR")
  episodes: int = option(500, "greedy episodes", positive=True)
  seed: int = seed_option()
  out: str = option("results/evaluate", "the results folder", path="folder")
  rerun: str | None = option(None, "record the greedy episodes for rerun", metavar="OUT.rrd",
                             path="file")
  rerun_every: int = option(1, "record every N-th episode's play", positive=True)


def evaluate(checkpoint_dir, episodes: int, seed: int, out=None, progress=None, recorders=()) -> dict:
  """Greedy play (no exploration, no learning) of a saved policy; writes out/summary.json."""
  if out is not None:
    runs.check_folder(out)
  saved = load_checkpoint(pathlib.Path(checkpoint_dir) / "checkpoint.npz")
  config = config_from_checkpoint(saved)
  learner = make_learner(config, learn=False)
  try:
    learner.load_state(saved)
  except (ValueError, TypeError) as e:
    raise ValueError(f"{checkpoint_dir}/checkpoint.npz does not fit its run: {e}") from None
  learner.action_counts[:] = 0
  env = tasks.load(seed=seed, **config.task())
  durations = Durations()
  Runner(env, config.team(learner), [durations, *recorders]).run(episodes, progress)
  result = summarize(durations.ends)
  result.update(hold_fraction=float(learner.action_counts[0] / max(learner.action_counts.sum(), 1)),
                checkpoint=str(checkpoint_dir), seed=seed, trained_hours=int(saved["cycles"]) /
                CYCLES_PER_HOUR)
  if out is not None:
    atomic.write_json(pathlib.Path(out) / "summary.json", result)
  return result
