"""A rerun recording of play: the field, the players by team with headings and skills, the ball,
and every decision, on a `cycle` timeline and a `sim_time` timeline.
"""

import math

import numpy as np
import rerun as rr

from keepaway_mj import params
from keepaway_mj.experiments.runner import Recorder
from keepaway_mj.skills import SKILL_NAMES

KEEPER_COLOUR, TAKER_COLOUR = (40, 90, 220), (220, 40, 40)
BALL_COLOUR, LINE_COLOUR, CONE_COLOUR = (245, 245, 245), (255, 255, 255), (255, 220, 60)
CONE_LENGTH = 6.0       # m drawn along each edge of a limited-vision view cone


class RerunView(Recorder):
  """Logs every cycle of every episode to a rerun `RecordingStream`."""

  def __init__(self, recording: rr.RecordingStream, keepers: int, takers: int, region: float,
               vision: str):
    self.rec, self.keepers, self.takers, self.vision = recording, keepers, takers, vision
    self.names = [f"keeper_{i}" for i in range(keepers)] + [f"taker_{j}" for j in range(takers)]
    half = region / 2
    corners = [[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0],
               [-half, -half, 0]]
    self.rec.log("field/boundary", rr.LineStrips3D([corners], colors=[LINE_COLOUR], radii=0.05),
                 static=True)

  def _time(self, runner) -> None:
    self.rec.set_time("cycle", sequence=runner.total_cycles)
    self.rec.set_time("sim_time", duration=runner.total_cycles * params.TIMING.cycle_s)

  def on_cycle(self, runner) -> None:
    self._time(runner)
    pos, _, heading = runner.env.physics.state()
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
    if self.vision == "limited":
      half = math.radians(params.VISION.cone_deg / 2)
      cones = []
      for (x, y, _), h in zip(xyz, heading):
        edge = lambda a: [x + CONE_LENGTH * math.cos(h + a), y + CONE_LENGTH * math.sin(h + a), 1.0]
        cones.append([edge(half), [x, y, 1.0], edge(-half)])
      self.rec.log("field/view_cones", rr.LineStrips3D(cones, colors=[CONE_COLOUR], radii=0.02))

  def on_decision(self, runner, decision) -> None:
    self._time(runner)
    if decision.action == 0:
      text = f"{self.names[decision.forward]}: HoldBall"
    else:
      text = f"{self.names[decision.forward]}: PassBall({decision.action})"
    self.rec.log("decisions", rr.TextLog(text))

  def on_episode_end(self, runner, end) -> None:
    self._time(runner)
    self.rec.log("episodes", rr.TextLog(
        f"episode {end.episode} ended ({end.reason}) after {end.duration_s:.1f} s"))
