"""Rerun recordings of play and of learning.

`RerunView` records the field, the players by team with headings, where they look
(body + neck, and the view cone under limited vision) and skills, the ball,
and every decision, on a `cycle` timeline and a `sim_time` timeline, for every N-th
episode.  When the decision policy is a tile-coded learner it also logs the deciding
forward's value of every action at each decision.  `LearningCurveView` logs each
episode's duration, and a running mean, against simulated training time on a
timeline of its own.  `recording` opens an .rrd file with a default blueprint: the
field, the action values and the learning curve side by side.
"""

import contextlib
import math
import pathlib

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from keepaway_mj import params
from keepaway_mj.play.runner import Recorder
from keepaway_mj.skills import SKILL_NAMES

KEEPER_COLOUR, TAKER_COLOUR = (40, 90, 220), (220, 40, 40)
BALL_COLOUR, LINE_COLOUR, CONE_COLOUR = (245, 245, 245), (255, 255, 255), (255, 220, 60)
CONE_LENGTH = 6.0       # m drawn along each edge of a limited-vision view cone


BLUEPRINT = rrb.Blueprint(
    rrb.Horizontal(
        rrb.Spatial3DView(origin="/field", name="field"),
        rrb.Vertical(rrb.TimeSeriesView(origin="/q_values", name="action values at decisions"),
                     rrb.TimeSeriesView(origin="/learning_curve", name="learning curve"),
                     rrb.TextLogView(origin="/decisions", name="decisions")),
        column_shares=[3, 2]),
    collapse_panels=True)


@contextlib.contextmanager
def recording(path, recording_id: str):
  """An .rrd recording written beside `path` and renamed into place when the block ends cleanly."""
  path = pathlib.Path(path)
  if path.suffix != ".rrd":
    raise ValueError(f"the rerun recording must be an .rrd file, got {str(path)!r}")
  path.parent.mkdir(parents=True, exist_ok=True)
  partial = path.with_name(f".{path.name}.partial")
  rec = rr.RecordingStream("keepaway_mj", recording_id=recording_id)
  rec.save(partial)
  rec.send_blueprint(BLUEPRINT)
  try:
    yield rec
  except BaseException:
    rec.disconnect()
    partial.unlink(missing_ok=True)
    raise
  rec.disconnect()
  partial.replace(path)


class RerunView(Recorder):
  """Logs every cycle of every `every`-th episode to a rerun `RecordingStream`."""

  def __init__(self, recording: rr.RecordingStream, keepers: int, takers: int, region: float,
               vision: str, every: int = 1):
    if not (isinstance(every, int) and every >= 1):
      raise ValueError(f"rerun_every must be a positive integer, got {every!r}")
    self.rec, self.keepers, self.takers, self.vision = recording, keepers, takers, vision
    self.every = every
    self.actions = ["hold"] + [f"pass_{k}" for k in range(1, keepers)]
    self.names = [f"keeper_{i}" for i in range(keepers)] + [f"taker_{j}" for j in range(takers)]
    half = region / 2
    corners = [[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0],
               [-half, -half, 0]]
    self.rec.log("field/boundary", rr.LineStrips3D([corners], colors=[LINE_COLOUR], radii=0.05),
                 static=True)

  def _time(self, runner) -> None:
    self.rec.set_time("cycle", sequence=runner.total_cycles)
    self.rec.set_time("sim_time", duration=runner.total_cycles * params.TIMING.cycle_s)

  def _recorded(self, runner) -> bool:
    return runner.episode % self.every == 0

  def on_cycle(self, runner) -> None:
    if not self._recorded(runner):
      return
    self._time(runner)
    pos, _, heading, neck = runner.env.physics.state()
    players = pos[1:]
    modes = runner.team.modes
    labels = [f"{n}: {SKILL_NAMES[m]}" for n, m in zip(self.names, modes)]
    k = self.keepers
    z = np.zeros((len(players), 1))
    xyz = np.hstack([players, z + 1.0])
    self.rec.log("field/ball", rr.Points3D([[pos[0, 0], pos[0, 1], params.BALL.radius]],
                                           radii=params.BALL.radius, colors=[BALL_COLOUR]))
    self.rec.log("field/keepers", rr.Points3D(xyz[:k], radii=params.PLAYER.radius,
                                              colors=[KEEPER_COLOUR], labels=labels[:k]))
    self.rec.log("field/takers", rr.Points3D(xyz[k:], radii=params.PLAYER.radius,
                                             colors=[TAKER_COLOUR], labels=labels[k:]))
    facing = np.stack([np.cos(heading), np.sin(heading), np.zeros_like(heading)], axis=1)
    self.rec.log("field/headings", rr.Arrows3D(origins=xyz, vectors=0.9 * facing,
                                               colors=[KEEPER_COLOUR] * k + [TAKER_COLOUR] * (
                                                   len(players) - k)))
    # Where each player looks: the view cone and the see are centred on body + neck.
    gaze = heading + neck
    looking = np.stack([np.cos(gaze), np.sin(gaze), np.zeros_like(gaze)], axis=1)
    self.rec.log("field/gaze", rr.Arrows3D(origins=xyz + [0.0, 0.0, 0.2], vectors=0.6 * looking,
                                           colors=[CONE_COLOUR]))
    if self.vision == "limited":
      half = math.radians(params.VISION.cone_deg / 2)
      cones = []
      for (x, y, _), h in zip(xyz, gaze):
        edge = lambda a: [x + CONE_LENGTH * math.cos(h + a), y + CONE_LENGTH * math.sin(h + a), 1.0]
        cones.append([edge(half), [x, y, 1.0], edge(-half)])
      self.rec.log("field/view_cones", rr.LineStrips3D(cones, colors=[CONE_COLOUR], radii=0.02))

  def on_decision(self, runner, decision) -> None:
    if not self._recorded(runner):
      return
    self._time(runner)
    policy = runner.team.policy
    if hasattr(policy, "q") and hasattr(policy, "coder"):
      q = policy.q(decision.forward, policy.coder.tiles(decision.state))
      for name, value in zip(self.actions, q):
        self.rec.log(f"q_values/{self.names[decision.forward]}/{name}", rr.Scalars(float(value)))
    if decision.action == 0:
      text = f"{self.names[decision.forward]}: HoldBall"
    else:
      text = f"{self.names[decision.forward]}: PassBall({decision.action})"
    self.rec.log("decisions", rr.TextLog(text))

  def on_episode_end(self, runner, end) -> None:
    if not self._recorded(runner):
      return
    self._time(runner)
    self.rec.log("episodes", rr.TextLog(
        f"episode {end.episode} ended ({end.reason}) after {end.duration_s:.1f} s"))


class LearningCurveView(Recorder):
  """Episode durations against simulated training time, on the `training_time` timeline."""

  def __init__(self, recording: rr.RecordingStream, window: int = 100):
    self.rec, self.window, self.recent = recording, window, []

  def on_episode_end(self, runner, end) -> None:
    self.recent = (self.recent + [end.duration_s])[-self.window:]
    # Only the training timeline: this curve has no place on the cycle timelines.
    self.rec.reset_time()
    self.rec.set_time("training_time", duration=end.end_cycle * params.TIMING.cycle_s)
    self.rec.log("learning_curve/duration_s", rr.Scalars(end.duration_s))
    self.rec.log(f"learning_curve/mean_of_{self.window}", rr.Scalars(float(np.mean(self.recent))))
