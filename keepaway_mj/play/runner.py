"""The runner: the one episode loop.

Each cycle it carries the observation to the team and the team's action back to
`env.step`.  It emits events to recorders: `on_decision` for every decision step,
`on_cycle` after every step, `on_episode_end` once per episode.  An experiment is
a runner plus recorders plus a configuration, never a new loop.
"""

import dataclasses

from keepaway_mj import params
from keepaway_mj.decisions.policy_space import Decision, Team


@dataclasses.dataclass(frozen=True)
class EpisodeEnd:
  """How an episode ended.  Cycles count from the start of the run."""

  episode: int
  start_cycle: int
  end_cycle: int
  reason: str

  @property
  def cycles(self) -> int:
    return self.end_cycle - self.start_cycle

  @property
  def duration_s(self) -> float:
    return self.cycles * params.TIMING.cycle_s


class Recorder:
  """Subscribes to the runner's events; override the ones you need."""

  def on_decision(self, runner: "Runner", decision: Decision) -> None:
    pass

  def on_cycle(self, runner: "Runner") -> None:
    pass

  def on_episode_end(self, runner: "Runner", end: EpisodeEnd) -> None:
    pass


def _overrides(recorder, name):
  return getattr(type(recorder), name) is not getattr(Recorder, name)


class Runner:
  """Plays episodes of `env` (a keepaway task) with `team`, telling `recorders` what happens."""

  def __init__(self, env, team: Team, recorders=()):
    self.env, self.team = env, team
    self.task = env.task
    self.recorders = list(recorders)
    # Only recorders that listen are called: the loop runs 10,000 times a second.
    self._on_cycle = [r for r in self.recorders if _overrides(r, "on_cycle")]
    self._on_decision = [r for r in self.recorders if _overrides(r, "on_decision")]
    self.episode = 0
    self.total_cycles = 0
    self.step = None

  def play(self):
    """One episode as a generator: the one episode loop.

    At each decision step it yields (forward, state variables, cycle) and expects the
    action back through `send`; it returns the `EpisodeEnd`.  `run_episode` answers with
    the team's decision policy; the gymnasium adapter answers with its caller's actions.
    """
    env, team, task = self.env, self.team, self.task
    start = self.total_cycles
    self.step = env.reset()
    team.reset()
    policy_cycle = team.policy is not None and team.policy.wants_cycles
    while True:
      deciding = team.plan(self.step.observation)
      if policy_cycle:
        team.policy.on_cycle(team.forward_has_ball())
      for forward in deciding:
        state = team.states[forward].copy()
        action = yield forward, state, task.cycle
        team.carry_out(forward, action)
        if self._on_decision:
          decision = Decision(forward, state, int(action), task.cycle)
          for r in self._on_decision:
            r.on_decision(self, decision)
      self.step = env.step(team.send())
      self.total_cycles += 1
      for r in self._on_cycle:
        r.on_cycle(self)
      if self.step.last():
        break
    end = EpisodeEnd(self.episode, start, self.total_cycles, task.end_reason)
    if team.policy is not None:
      team.policy.end_episode(task.cycle)
    for r in self.recorders:
      r.on_episode_end(self, end)
    self.episode += 1
    return end

  def run_episode(self) -> EpisodeEnd:
    """Plays one episode to its end with the team's decision policy."""
    policy = self.team.policy
    game = self.play()
    try:
      forward, state, cycle = next(game)
      while True:
        action = policy.decide(state, forward, cycle)
        try:
          forward, state, cycle = game.send(action)
        except ValueError as e:
          raise ValueError(f"decision policy {type(policy).__name__}: {e}") from None
    except StopIteration as stop:
      return stop.value

  def run(self, episodes: int, progress=None) -> list[EpisodeEnd]:
    """Plays `episodes` episodes; `progress` (e.g. a tqdm bar) is updated once per episode."""
    ends = []
    for _ in range(episodes):
      ends.append(self.run_episode())
      if progress is not None:
        progress.update(1)
    return ends
