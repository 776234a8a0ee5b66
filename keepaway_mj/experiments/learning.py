"""Policy learning (Section 6): one learning run, checkpointed and resumable.

A run is a pure function of its configuration, seed included.  It writes into one
folder: `config.json`, `curve.csv` (one row per episode), `checkpoint.npz` (weights,
learner and task state, no pickle; `keepaway_mj.records`), `summary.json` and
`learning_curve.png`.  The curve and then the checkpoint are rewritten, each atomically,
every few minutes and at the end, always between episodes; the checkpoint holds the
run's identity and the curve's checksum, so `resume` continues exactly where the
checkpoint left off, refuses a curve or checkpoint of another run, and the finished
curve is identical to an uninterrupted run's.  `greedy` evaluates a run's policy.

`init_from` starts a run from another finished run's weights (3v2 onto 4v3, say), mapped
through `learning.transfer` (Taylor, Stone & Liu 2007); only the start uses them, so a
resume continues from the run's own checkpoint and needs the source no longer.
"""

import dataclasses
import hashlib
import json
import pathlib
import time

import numpy as np

from keepaway_mj import atomic, kernels, seeding
from keepaway_mj.configs import TaskConfig, option
from keepaway_mj.experiments import curves
from keepaway_mj.learning import LEARNERS, OPTIONS as LEARNER_OPTIONS
from keepaway_mj.learning import defaults as learner_defaults
from keepaway_mj.learning import tilings as tiling_presets
from keepaway_mj.learning import transfer
from keepaway_mj.learning.q_learning import COUNTERS
from keepaway_mj.play.recorders import Curve
from keepaway_mj.play.runner import Runner
from keepaway_mj.records import checkpoint, curve, paths, runs
from keepaway_mj.records.curve import CYCLES_PER_HOUR

# The settings a resume may change: more hours extend a run; checkpoints' spacing is wall time.
RESUMABLE = ("hours", "checkpoint_minutes")
# Settings added after runs were checkpointed: unset (None), each stays out of the run's
# identity, so those runs keep theirs and resume.
ADDED_LATER = ("init_from",)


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
  init_from: str | None = option(None, "start from this finished run's weights, mapped onto "
                                 "this game (3v2 onto 4v3, say; the tilings must agree)",
                                 metavar="RUN")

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


def tile_coder(config: LearnConfig):
  """The configured tile coder."""
  return tiling_presets.preset(config.tilings, config.keepers, config.takers, config.memory)


def make_learner(config: LearnConfig, learn: bool = True):
  """The configured learner, over the configured tile coder."""
  coder = tile_coder(config)
  learner = LEARNERS[config.learner]
  settings = {name: getattr(config, name) for name in learner_defaults(learner)}
  return learner(config.keepers, coder, seed=seeding.derive(config.seed, "learner"), learn=learn,
                 **settings)


def run_identity(config: LearnConfig) -> str:
  """What makes a run this run: its config's hash, without the settings a resume may change."""
  fields = {k: v for k, v in dataclasses.asdict(config).items()
            if k not in RESUMABLE and not (k in ADDED_LATER and v is None)}
  return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:16]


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


def load_checkpoint(path) -> dict:
  """The checkpoint's arrays, its config checked too; ValueError saying why it cannot be used."""
  saved = checkpoint.load(path)
  config_from_checkpoint(saved, path)
  return saved


def config_from_checkpoint(saved, path="the checkpoint") -> LearnConfig:
  try:
    config = LearnConfig(**json.loads(str(saved["config"])))
    config.check()
  except (TypeError, ValueError) as e:
    raise ValueError(f"{path} holds no valid run config: {e}") from None
  return config


def initial_weights(config: LearnConfig) -> tuple:
  """(the start weights mapped from `config.init_from`'s run, that run's run_id); ValueError
  saying why the source cannot be used: missing, damaged, unfinished, larger, other tilings."""
  folder = pathlib.Path(config.init_from)
  where = f"init_from {config.init_from}"
  if not folder.is_dir():
    raise ValueError(f"{where}: no such run folder")
  try:
    saved = load_checkpoint(folder / "checkpoint.npz")
  except ValueError as e:
    raise ValueError(f"{where}: {e}") from None
  source = config_from_checkpoint(saved, folder / "checkpoint.npz")
  trained = int(saved["cycles"]) / CYCLES_PER_HOUR
  if int(saved["cycles"]) < round(source.hours * CYCLES_PER_HOUR):
    raise ValueError(f"{where}: the run is unfinished ({trained:.4g} of {source.hours:g} "
                     f"simulated hours); finish it with learn --resume {config.init_from}")
  source_coder, target_coder = tile_coder(source), tile_coder(config)
  weights = saved["weights"]
  if weights.shape != (source.keepers, source.keepers, source_coder.memory):
    raise ValueError(f"{where}: its weights have shape {weights.shape}, not its run's")
  try:
    mapped = transfer.transfer(weights, source_coder, target_coder,
                               (source.keepers, source.takers), (config.keepers, config.takers),
                               transfer.highs(config.keepers, config.takers, config.region))
  except ValueError as e:
    raise ValueError(f"{where} ({source.keepers}v{source.takers}, tilings {source.tilings}) "
                     f"cannot start this {config.keepers}v{config.takers} run (tilings "
                     f"{config.tilings}): {e}") from None
  return mapped, str(saved["run_id"]) if "run_id" in saved else None


def rerun_views(recording, config: LearnConfig, every: int, curve: bool = True) -> list:
  """The rerun recorders of a learning run: every `every`-th episode's play, and the curve."""
  from keepaway_mj.views.rerun_view import LearningCurveView, RerunView
  views = [RerunView(recording, config.keepers, config.takers, config.region, config.vision,
                     every)]
  return views + [LearningCurveView(recording)] if curve else views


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
  initial = None
  if not resume:
    if config.init_from is not None:
      initial = initial_weights(config)
    paths.check_folder(out, "the run's folder")
  with runs.locked(out):
    return _run(config, out, resume, initial, progress, interrupt_after, checkpoint_every_episodes,
                recorders, stop)


def _resume(out, config):
  """The checkpoint's arrays, the run's config and its curve rows, all checked to agree."""
  saved = load_checkpoint(out / "checkpoint.npz")
  saved_config = config_from_checkpoint(saved)
  if int(saved["version"]) < 4:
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
  rows = curve.parse(kept, out / "curve.csv")
  if len(rows) != episodes:
    raise ValueError(f"{out}/curve.csv has {len(rows)} episodes, the checkpoint {episodes}")
  if curve.digest(kept) != str(saved["curve_sha256"]):
    raise ValueError(f"{out}/curve.csv does not match the checkpoint: its first {episodes} "
                     "episodes were edited, or come from another run")
  return saved, config, rows


def _run(config, out, resume, initial, progress, interrupt_after, checkpoint_every_episodes,
         recorders, stop) -> dict:
  if resume:
    saved, config, rows = _resume(out, config)
  elif (out / "checkpoint.npz").exists():
    raise ValueError(f"{out} already holds a learning run; resume it (learn --resume {out}) or "
                     "choose another folder")
  game = config.game()
  env = game.task(config.seed)
  learner = make_learner(config)
  runner = Runner(env, game.team(learner), list(recorders))
  played, wall_before = Curve(), 0.0
  if resume:
    try:
      learner.load_state(saved)
      env.task.load_state(checkpoint.task_state(saved))
      runner.team.load_state(checkpoint.team_state(saved))
    except (ValueError, TypeError, KeyError) as e:
      raise ValueError(f"{out}/checkpoint.npz does not fit its run: {e}") from None
    runner.episode, runner.total_cycles = int(saved["episodes"]), int(saved["cycles"])
    played = Curve(rows)
    wall_before = float(saved["wall_s"])
    source_run_id = str(saved["source_run_id"]) if "source_run_id" in saved else None
  elif initial is not None:
    learner.weights[...], source_run_id = initial
  else:
    source_run_id = None
  atomic.write_json(out / "config.json", dataclasses.asdict(config))
  runner.recorders.append(played)
  target = round(config.hours * CYCLES_PER_HOUR)
  start, compile_before = time.perf_counter(), kernels.compile_seconds()
  last_save, cycles_at_start, episodes_here = start, runner.total_cycles, 0

  def save():
    # The curve first: a kill between the two renames leaves a longer curve, which the
    # resume trims to the checkpoint's episodes; the checkpoint is the commit.
    text = played.csv()
    atomic.write_text(out / "curve.csv", text)
    checkpoint.save(out / "checkpoint.npz", config=json.dumps(dataclasses.asdict(config)),
                    learner_kind=config.learner, learner_state=learner.state(),
                    run_id=run_identity(config), curve_sha256=curve.digest(text),
                    task_state=env.task.state(), team_state=runner.team.state(),
                    episodes=runner.episode,
                    cycles=runner.total_cycles, wall_s=wall_before + time.perf_counter() - start,
                    source_run_id=source_run_id)

  if progress is not None:
    progress.update(runner.total_cycles / CYCLES_PER_HOUR)
  while runner.total_cycles < target:
    end = runner.run_episode()
    episodes_here += 1
    if progress is not None:
      progress.update(end.cycles / CYCLES_PER_HOUR)
    now = time.perf_counter()
    if stop is not None and stop():
      save()
      raise runs.Interrupted(out, runner.episode, getattr(stop, "signal", None) or 2)
    if (now - last_save >= 60 * config.checkpoint_minutes or
        (checkpoint_every_episodes and runner.episode % checkpoint_every_episodes == 0)):
      save()
      last_save = now
    if interrupt_after is not None and episodes_here >= interrupt_after:
      raise KeyboardInterrupt(f"interrupted after {episodes_here} episodes (test)")
  save()
  wall = wall_before + time.perf_counter() - start
  compile_s = kernels.compile_seconds() - compile_before
  if runner.total_cycles > cycles_at_start:
    play_s = time.perf_counter() - start - compile_s
    rate = (runner.total_cycles - cycles_at_start) / max(play_s, 1e-9)
  else:     # resumed when already finished: keep the speed it was measured at
    rate = previous_rate(out, runner.total_cycles, wall_before)
  result = summary(config, played.rows, learner, wall, rate, compile_s)
  if config.init_from is not None:
    result["init_from_run_id"] = source_run_id
  atomic.write_json(out / "summary.json", result)
  curves.plot_curve(played.rows, out / "learning_curve.png", config.window,
             f"{config.learner}-learning, α={config.alpha:g}, ε={config.epsilon:g}, "
             f"γ={config.gamma:g}, tilings {config.tilings}, {config.vision} vision")
  return result


def previous_rate(out, cycles: int, wall_s: float) -> float:
  """The speed summary.json recorded; without it (killed before writing it), the run's average."""
  try:
    return float(json.loads((out / "summary.json").read_text())["cycles_per_s"])
  except (OSError, ValueError, KeyError, TypeError):
    return cycles / max(wall_s, 1e-9)


