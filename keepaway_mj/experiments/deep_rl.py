"""Deep-RL runs on the simulated-hours axis: stable-baselines3 on the decision-level gymnasium env.

The optional extra `deep` (pip install "keepaway-mj[deep]": stable-baselines3 and torch,
whose CPU build suffices) supplies the algorithms; without it `require` says how to get it.

A run (`DeepJob`) trains one algorithm with SB3's default hyperparameters on
`gymnasium.make("keepaway_mj/Keepaway-v6")`, the public interface any user trains on, until
the task's cumulative simulated time reaches `hours`, ending after that episode as a `learn`
run does.  Into its folder it writes `curve.csv` (one row per episode, learn's format:
episodes over before any decision included, since they spend simulated time too),
`model.zip`, `summary.json`, and `greedy/summary.json`: `greedy_episodes` episodes of
deterministic play on the task seeded `seeding.derive(seed, "greedy")`, the starts a learn
run's greedy evaluation plays.  Two changes to plain SB3, both for the hours axis:
- SB3's schedules (DQN's exploration, which decays over the first 10% of training) count
  simulated hours instead of steps: there is no step budget, the run ends on the clock.
- The state variables are scaled to [0, 1] by the observation space's bounds (metres up to
  2 × region, angles up to 180°), as SB3's docs advise for its networks.
"""

import dataclasses
import inspect
import json
import pathlib
import time

import gymnasium
import numpy as np

from keepaway_mj import atomic, seeding
from keepaway_mj.experiments import engines
from keepaway_mj.experiments.benchmarks import summarize
from keepaway_mj.experiments.learning import LearnConfig
from keepaway_mj.play.game import Game
from keepaway_mj.play.recorders import Durations
from keepaway_mj.records import curve
from keepaway_mj.records.curve import CYCLES_PER_HOUR
from keepaway_mj.registry import Registry

ENV_ID = "keepaway_mj/Keepaway-v6"
INSTALL = 'pip install "keepaway-mj[deep]"'
# SB3's algorithms by their class names in stable_baselines3 (imported only when used).
ALGOS = Registry("deep-RL algorithm")
ALGOS.add("ppo", label="PPO (stable-baselines3)")("PPO")
ALGOS.add("dqn", label="DQN (stable-baselines3)")("DQN")
NO_STEP_BUDGET = 10 ** 15       # SB3 wants a step count; the run ends on the clock first
REHEARSAL_HOURS = 0.005
NOT_HYPERPARAMETERS = ("device", "verbose", "_init_setup_model")     # the run sets device="cpu"


def require():
  """stable_baselines3, with torch on one thread; ValueError naming the extra if absent."""
  try:
    import stable_baselines3
    import torch
  except ImportError as e:
    raise ValueError(f"the deep-RL baselines need stable-baselines3 and torch ({e.name} is "
                     f"missing): {INSTALL}") from None
  torch.set_num_threads(1)      # parallelism is across runs, never inside one
  return stable_baselines3


def available() -> bool:
  """Whether the `deep` extra is installed."""
  try:
    require()
  except ValueError:
    return False
  return True


def versions() -> dict:
  sb3 = require()
  import torch
  return {"stable_baselines3": sb3.__version__, "torch": torch.__version__}


class Clocked(gymnasium.ObservationWrapper):
  """The decision-level env as a run plays it: its task seeded once, at the first reset, so
  one runner counts the run's simulated time (`cycles`) and records every episode's end
  (`ends`); its actions counted; its observation scaled to [0, 1]."""

  def __init__(self, env, seed: int):
    super().__init__(env)
    self.high = env.observation_space.high
    self.observation_space = gymnasium.spaces.Box(0.0, 1.0, env.observation_space.shape,
                                                  np.float32)
    self.task_seed, self.runner, self.durations = seed, None, Durations()
    self.actions = np.zeros(env.action_space.n, dtype=np.int64)

  def reset(self, *, seed=None, options=None):
    if seed is not None:
      raise ValueError("a run's task is seeded once, by the run (a new seed restarts its clock)")
    first = self.runner is None
    out = super().reset(seed=self.task_seed if first else None, options=options)
    if first:     # the runner the seed made; an episode it ended before any decision is lost
      self.runner = self.env.unwrapped.runner
      self.runner.recorders.append(self.durations)
    return out

  def step(self, action):
    self.actions[int(action)] += 1
    return super().step(action)

  def observation(self, observation):
    return (observation / self.high).astype(np.float32)

  @property
  def cycles(self) -> int:
    return 0 if self.runner is None else self.runner.total_cycles

  @property
  def ends(self) -> list:
    return self.durations.ends


def make_env(game: Game, seed: int) -> Clocked:
  return Clocked(gymnasium.make(ENV_ID, takers_strategy=game.takers_strategy, **game.settings()),
                 seed)


class OnTheClock:
  """SB3's callback (a callable of its locals): stops training at the first episode end at or
  past `target` cycles, and reports each episode's simulated hours to `progress`."""

  def __init__(self, env: Clocked, target: int, progress=None):
    self.env, self.target, self.progress, self.counted = env, target, progress, 0

  def __call__(self, local, _globals) -> bool:
    ends = self.env.ends      # SB3's vector env has reset already: skipped starts are in
    if not ends or ends[-1].end_cycle == self.counted:
      return True
    if self.progress is not None:
      self.progress.update((ends[-1].end_cycle - self.counted) / CYCLES_PER_HOUR)
    self.counted = ends[-1].end_cycle
    return self.counted < self.target


def on_the_clock(algorithm: type, env: Clocked, target: int) -> type:
  """`algorithm` whose schedules' progress is the fraction of the run's simulated time played."""
  class Timed(algorithm):
    def _update_current_progress_remaining(self, num_timesteps, total_timesteps):
      self._current_progress_remaining = 1.0 - min(1.0, env.cycles / target)
  Timed.__name__ = algorithm.__name__
  return Timed


def defaults(algorithm: type) -> dict:
  """The constructor defaults of an SB3 algorithm (the hyperparameters a run uses)."""
  return {name: p.default for name, p in inspect.signature(algorithm).parameters.items()
          if isinstance(p.default, (int, float, str, bool)) and name not in NOT_HYPERPARAMETERS}


@dataclasses.dataclass(frozen=True)
class DeepJob(engines.Job):
  """One SB3 algorithm trained on one seed for `hours`, then its greedy evaluation."""

  folder: str
  algo: str
  game: Game
  train_hours: float
  seed: int
  greedy_episodes: int
  window: int = LearnConfig.window
  last_files = ("summary.json",)

  @property
  def hours(self) -> float:
    return self.train_hours

  def done(self, root) -> bool:
    folder = pathlib.Path(root) / self.folder
    return (folder / "summary.json").exists() and (folder / "greedy" / "summary.json").exists()

  def rehearsal(self) -> str:
    return repr((self.algo, self.game))

  def rehearse(self, folder) -> None:
    dataclasses.replace(self, train_hours=REHEARSAL_HOURS, greedy_episodes=1)(folder)

  def __call__(self, folder, progress=None) -> None:
    """Trains unless a finished training is there (then only evaluates), then evaluates."""
    folder = pathlib.Path(folder)
    if not ((folder / "summary.json").exists() and (folder / "model.zip").exists()):
      self.train(folder, progress)
    elif progress is not None:
      progress.update(self.hours)
    self.evaluate(folder)

  def train(self, folder: pathlib.Path, progress=None) -> dict:
    sb3 = require()
    algorithm = getattr(sb3, ALGOS[self.algo])
    target = round(self.hours * CYCLES_PER_HOUR)
    env = make_env(self.game, self.seed)
    own = seeding.derive(self.seed, "learner")
    sb3.common.utils.set_random_seed(own)     # the network's start and its sampling
    model = on_the_clock(algorithm, env, target)("MlpPolicy", env, device="cpu", verbose=0)
    model.action_space.seed(own)              # DQN's random actions
    wall, cpu = time.perf_counter(), time.process_time()
    model.learn(NO_STEP_BUDGET, callback=OnTheClock(env, target, progress))
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    ends = [e for e in env.ends if e.start_cycle < target]     # those played before the end
    rows = [curve.row(e) for e in ends]
    durations = np.array([r[2] for r in rows])
    result = {"algo": self.algo, "seed": self.seed, "game": dataclasses.asdict(self.game),
              "sim_hours": rows[-1][1], "episodes": len(rows), "steps": int(model.num_timesteps),
              "final_mean_s": float(durations[-self.window:].mean()), "window": self.window,
              "first_500_mean_s": float(durations[:500].mean()),
              "hold_fraction": float(env.actions[0] / max(env.actions.sum(), 1)),
              "wall_s": round(wall, 2), "cpu_s": round(cpu, 2),
              "cycles_per_s": round(ends[-1].end_cycle / max(wall, 1e-9)),
              "hyperparameters": defaults(algorithm), "versions": versions()}
    atomic.write_text(folder / "curve.csv", curve.text(rows))
    with atomic.replacing(folder / "model.zip", "wb") as f:
      model.save(f)
    atomic.write_json(folder / "summary.json", result)     # the training's commit
    return result

  def evaluate(self, folder: pathlib.Path) -> dict:
    """Greedy (deterministic) play of the saved model; writes greedy/summary.json."""
    sb3 = require()
    model = getattr(sb3, ALGOS[self.algo]).load(folder / "model.zip", device="cpu")
    env = make_env(self.game, seeding.derive(self.seed, "greedy"))
    observation, _ = env.reset()
    while len(env.ends) < self.greedy_episodes:
      action, _ = model.predict(observation, deterministic=True)
      observation, _, terminated, truncated, _ = env.step(action)
      if (terminated or truncated) and len(env.ends) < self.greedy_episodes:
        observation, _ = env.reset()
    result = summarize(env.ends[:self.greedy_episodes])
    result.update(hold_fraction=float(env.actions[0] / max(env.actions.sum(), 1)),
                  seed=seeding.derive(self.seed, "greedy"),
                  trained_hours=json.loads((folder / "summary.json").read_text())["sim_hours"])
    atomic.write_json(folder / "greedy" / "summary.json", result)
    return result
