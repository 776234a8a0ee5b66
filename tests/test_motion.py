"""Exact server motion: every cycle of the task equals a plain-Python transcription of the
soccer server's cycle (reference sheet, "Commands", "The cycle, in the server's order",
"Collisions"), written here independently of keepaway_mj/tasks/actuation.py.  Its numbers
are the server's own as `params` holds them, in the server's units; the figures the sheet
quotes (a kicked ball rolls 2.7, 5.238, 7.62372 m) are worked out from them as the server
does, cycle by cycle."""

import copy
import functools
import math

import numpy as np
import pytest

from conftest import DASH, KICK, NONE, TURN
from keepaway_mj import params, tasks

BALL_RADIUS, PLAYER_RADIUS = params.BALL.radius, params.PLAYER.radius
BALL_DECAY, PLAYER_DECAY = params.BALL.decay, params.PLAYER.decay
BALL_SPEED_MAX, PLAYER_SPEED_MAX = params.BALL.speed_max, params.PLAYER.speed_max
BALL_ACCEL_MAX, PLAYER_ACCEL_MAX = params.BALL.accel_max, params.PLAYER.accel_max
KICKABLE_MARGIN = params.KICK.kickable_margin
TOUCH = PLAYER_RADIUS + BALL_RADIUS
KICKABLE = TOUCH + KICKABLE_MARGIN           # centre to centre
KICK_POWER_RATE, DASH_POWER_RATE = params.KICK.power_rate, params.DASH.power_rate
KICK_FULL = params.KICK.power_max * KICK_POWER_RATE      # a full kick at f = 1, m/cycle²
DASH_FULL = params.DASH.power_max * DASH_POWER_RATE      # a full dash, m/cycle²
DIR_WEIGHT, DIST_WEIGHT = params.KICK.dir_weight, params.KICK.dist_weight
INERTIA_MOMENT = params.TURN.inertia_moment
NECK_MAX = math.radians(params.TURN.neck_max_deg)
COLLISION_PASSES, BOUNCE = params.COLLISION.passes, params.COLLISION.bounce
EPS, WIDEN = params.COLLISION.eps, params.COLLISION.widen   # rcssserver's utility.h and calcCollisionPos
WIDEN_STEPS = params.COLLISION.widen_steps
TOL = 1e-9


def rolled(speed, decay, cycles, accel=0.0, pushes=0, speed_max=math.inf):
  """How far a body starting at `speed` has moved after each of `cycles` cycles, as the server
  moves it: pushed by `accel` in the first `pushes` (speed capped), moved, then decayed."""
  out, x = [], 0.0
  for k in range(cycles):
    if k < pushes:
      speed = min(speed + accel, speed_max)
    x += speed
    out.append(x)
    speed *= decay
  return out


def kick_factor(distance, angle_deg):
  """The server's kick effectiveness for a ball `distance` m away, `angle_deg` off the body."""
  gap = max(distance - TOUCH, 0.0)
  return 1.0 - DIR_WEIGHT * abs(angle_deg) / 180.0 - DIST_WEIGHT * gap / KICKABLE_MARGIN


def wrap(a):
  return (a + math.pi) % (2 * math.pi) - math.pi


class Server:
  """The server's state in plain Python: object 0 is the ball, object i + 1 is player i.

  Velocities are the stored ones (after the decay); headings and necks in radians.
  """

  eps, widen_steps = EPS, WIDEN_STEPS

  def __init__(self, pos, vel, heading, neck):
    self.pos = [[float(x), float(y)] for x, y in pos]
    self.vel = [[float(x), float(y)] for x, y in vel]
    self.heading = [float(h) for h in heading]
    self.neck = [float(n) for n in neck]
    self.collided = []

  @classmethod
  def of(cls, env):
    p = env.physics
    return cls(p.positions(), p.velocities(), p.headings(), p.necks())

  def cycle(self, action):
    """One server cycle without noise: commands, motion, then collisions."""
    players = len(self.heading)
    accel = [[0.0, 0.0] for _ in range(players + 1)]
    for i in range(players):
      kind = int(action["command"][i])
      power = float(action["power"][i]) * 100.0
      moment = float(action["direction"][i]) * 180.0       # degrees
      h = self.heading[i]
      if kind == TURN:
        speed = math.hypot(*self.vel[i + 1])
        self.heading[i] = wrap(h + math.radians(moment) / (1.0 + INERTIA_MOMENT * speed))
      elif kind == DASH:
        a = power * DASH_POWER_RATE                    # along the body only
        accel[i + 1][0] += a * math.cos(h)
        accel[i + 1][1] += a * math.sin(h)
      elif kind == KICK:
        dx = self.pos[0][0] - self.pos[i + 1][0]
        dy = self.pos[0][1] - self.pos[i + 1][1]
        distance = math.hypot(dx, dy)
        if distance <= KICKABLE:
          off = math.degrees(wrap(math.atan2(dy, dx) - h))
          f = kick_factor(distance, off)         # in [0.5, 1] (the sheet): the gap is never negative
          a = power * KICK_POWER_RATE * f
          angle = h + math.radians(moment)
          accel[0][0] += a * math.cos(angle)           # kicks of several players add up
          accel[0][1] += a * math.sin(angle)
      neck = self.neck[i] + math.radians(float(action["neck"][i]) * 180.0)
      self.neck[i] = min(NECK_MAX, max(-NECK_MAX, neck))
    for k in range(players + 1):
      ball = k == 0
      accel_max = BALL_ACCEL_MAX if ball else PLAYER_ACCEL_MAX
      speed_max = BALL_SPEED_MAX if ball else PLAYER_SPEED_MAX
      decay = BALL_DECAY if ball else PLAYER_DECAY
      ax, ay = accel[k]
      vx, vy = self.vel[k]
      if ax != 0.0 or ay != 0.0:
        a = math.hypot(ax, ay)
        if a > accel_max:
          ax, ay = ax * accel_max / a, ay * accel_max / a
        vx, vy = vx + ax, vy + ay
        speed = math.hypot(vx, vy)
        if speed > speed_max:
          vx, vy = vx * speed_max / speed, vy * speed_max / speed
      # (noise off)
      self.pos[k][0] += vx
      self.pos[k][1] += vy
      self.vel[k] = [vx * decay, vy * decay]
    self.collide()

  def collide(self, slack=0.0):
    """rcssserver's `Stadium::collisions`: split every overlapping pair to (r_a + r_b)/2 + EPS
    either side of its midpoint (`calcCollisionPos`, widened ×1.0001 up to 10 times while still
    overlapping), each object to the mean of its split positions, up to 10 passes; then
    collided velocities × −0.1.

    A pair overlaps when its distance is under r_a + r_b + `slack` (see `outcomes`).
    """
    n = len(self.pos)
    radius = [BALL_RADIUS] + [PLAYER_RADIUS] * (n - 1)
    collided = [False] * n
    for _ in range(COLLISION_PASSES):
      sums = [[0.0, 0.0, 0] for _ in range(n)]
      overlap = False
      for a in range(n):
        for b in range(a + 1, n):
          reach = radius[a] + radius[b]
          if math.dist(self.pos[a], self.pos[b]) >= reach + slack:
            continue
          overlap = True
          collided[a] = collided[b] = True
          for k, p in zip((a, b), self.split(self.pos[a], self.pos[b], reach)):
            sums[k][0] += p[0]
            sums[k][1] += p[1]
            sums[k][2] += 1
      if not overlap:
        break
      for k in range(n):
        if sums[k][2]:
          self.pos[k] = [sums[k][0] / sums[k][2], sums[k][1] / sums[k][2]]
    for k in range(n):
      if collided[k]:
        self.vel[k] = [BOUNCE * self.vel[k][0], BOUNCE * self.vel[k][1]]
    self.collided = [k for k in range(n) if collided[k]]

  def split(self, a, b, reach):
    """`calcCollisionPos`: a's and b's positions, (r_a + r_b)/2 + EPS from their midpoint."""
    mid = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]
    half = reach / 2 + self.eps
    to_a = [a[0] - mid[0], a[1] - mid[1]]
    to_b = [b[0] - mid[0], b[1] - mid[1]]
    to_a = [v * half / max(math.hypot(*to_a), EPS) for v in to_a]   # PVector::normalize
    to_b = [v * half / max(math.hypot(*to_b), EPS) for v in to_b]
    for _ in range(self.widen_steps):
      pa = [mid[0] + to_a[0], mid[1] + to_a[1]]
      pb = [mid[0] + to_b[0], mid[1] + to_b[1]]
      if math.dist(pa, pb) >= reach:
        break
      to_a = [v * WIDEN for v in to_a]
      to_b = [v * WIDEN for v in to_b]
    return [mid[0] + to_a[0], mid[1] + to_a[1]], [mid[0] + to_b[0], mid[1] + to_b[1]]


def outcomes(server, action):
  """The cycle's results with pairs within 1e-12 of touching counted as overlapping, and as
  apart.  Where a crowd's means leave a pair within 1e-16 of touching, that difference in the
  moved positions decides whether it overlaps in the next pass or cycle, and that changes the
  means and the bounces: the rule is ill-conditioned there, and the two readings differ."""
  results = []
  for slack in (1e-12, -1e-12):
    s = copy.deepcopy(server)
    s.collide = functools.partial(Server.collide, s, slack)
    s.cycle(action)
    results.append(s)
  return results


def same(a, b):
  """Whether two transcriptions (or an env and a transcription) agree to 1e-9."""
  try:
    assert_same(a, b)
  except AssertionError:
    return False
  return True


def assert_same(env, server):
  """The env's positions, velocities, headings and necks equal the transcription's to 1e-9."""
  p = Server.of(env) if hasattr(env, "physics") else env
  np.testing.assert_allclose(p.pos, server.pos, rtol=0, atol=TOL)
  np.testing.assert_allclose(p.vel, server.vel, rtol=0, atol=TOL)
  turned = (np.array(p.heading) - server.heading + np.pi) % (2 * np.pi) - np.pi
  np.testing.assert_allclose(turned, 0.0, atol=TOL)
  np.testing.assert_allclose(p.neck, server.neck, rtol=0, atol=TOL)


def field(keepers=3, takers=2):
  """A noise-free, reset task on the largest region, so nothing goes out."""
  env = tasks.load(keepers=keepers, takers=takers, region=200.0, noise=False, seed=0)
  env.reset()
  return env


def setup(env, pos, vel=None, heading=None, neck=None):
  """Places the objects (others far away, apart) and returns the matching transcription."""
  n = env.task.players
  positions = np.array([[60.0 - 5.0 * i, 80.0] for i in range(n + 1)])
  positions[:len(pos)] = pos
  velocities = np.zeros((n + 1, 2))
  if vel is not None:
    velocities[:len(vel)] = vel
  headings = np.zeros(n)
  if heading is not None:
    headings[:len(heading)] = heading
  necks = np.zeros(n)
  if neck is not None:
    necks[:len(neck)] = neck
  p = env.physics
  p.set_positions(positions)
  p.set_velocities(velocities)
  p.set_headings(headings)
  p.set_necks(necks)
  p.forward()
  server = Server.of(env)
  assert_same(env, server)
  return server


def run(env, server, actions):
  """Steps the env and the transcription side by side, comparing after every cycle.

  Returns the env's positions, stored velocities and headings after each cycle.
  """
  trace = []
  for action in actions:
    env.task.referee.reset()         # hand-built scenes must not end as "taken"
    step = env.step(action)
    assert not step.last()
    server.cycle(action)
    assert_same(env, server)
    p = env.physics
    trace.append((p.positions().copy(), p.velocities().copy(), p.headings().copy()))
  return trace


def act(players, **per_player):
  """An action with `per_player[i] = (command, power, direction[, neck])` for the named players."""
  action = tasks.no_op(players)
  for key, values in per_player.items():
    i = int(key[1:])
    values = tuple(values) + (0.0,) * (4 - len(values))
    for name, v in zip(("command", "power", "direction", "neck"), values):
      action[name][i] = v
  return action


def idle_for(players, cycles):
  return [tasks.no_op(players) for _ in range(cycles)]


def test_a_kicked_ball_rolls_the_servers_distances():
  env = field()
  # Keeper 0 at the origin facing +x, the ball touching it straight ahead: f = 1.
  server = setup(env, [[TOUCH, 0.0], [0.0, 0.0]])
  trace = run(env, server, [act(5, p0=(KICK, 1.0, 0.0))] + idle_for(5, 19))
  moved = [pos[0, 0] - TOUCH for pos, _, _ in trace]
  np.testing.assert_allclose(moved[:4], rolled(KICK_FULL, BALL_DECAY, 4), atol=TOL)
  np.testing.assert_allclose(trace[0][1][0], [KICK_FULL * BALL_DECAY, 0.0], atol=TOL)
  np.testing.assert_allclose([pos[0, 1] for pos, _, _ in trace], 0.0, atol=TOL)
  np.testing.assert_allclose(trace[-1][0][1], [0.0, 0.0], atol=TOL)   # the kicker stays


def test_a_kick_at_an_angle_and_off_centre_ball():
  env = field()
  # Ball 30° off the heading at 0.8 m; kick 90° left of a body facing 60°.
  h = math.radians(60.0)
  ball = 0.8 * np.array([math.cos(h - math.radians(30)), math.sin(h - math.radians(30))])
  server = setup(env, [ball, [0.0, 0.0]], heading=[h])
  trace = run(env, server, [act(5, p0=(KICK, 0.7, 0.5))] + idle_for(5, 19))
  f = kick_factor(0.8, 30)
  v = 0.7 * KICK_FULL * f * np.array([math.cos(h + math.pi / 2), math.sin(h + math.pi / 2)])
  np.testing.assert_allclose(trace[0][0][0], ball + v, atol=TOL)
  np.testing.assert_allclose(trace[0][1][0], BALL_DECAY * v, atol=TOL)


def test_a_full_dash_then_coasting():
  env = field()
  h = math.radians(30.0)
  server = setup(env, [[0.0, 0.0], [5.0, 5.0]], heading=[h])
  trace = run(env, server, [act(5, p0=(DASH, 1.0))] * 5 + idle_for(5, 15))
  along = [(pos[1] - [5.0, 5.0]) @ [math.cos(h), math.sin(h)] for pos, _, _ in trace]
  dashed = rolled(0.0, PLAYER_DECAY, 6, DASH_FULL, 5, PLAYER_SPEED_MAX)    # 0.6, 1.44, 2.376 ...
  np.testing.assert_allclose(along[:6], dashed, atol=TOL)
  across = [(pos[1] - [5.0, 5.0]) @ [-math.sin(h), math.cos(h)] for pos, _, _ in trace]
  np.testing.assert_allclose(across, 0.0, atol=TOL)
  # Stored speeds are the moved distances times the decay.
  np.testing.assert_allclose(np.hypot(*trace[0][1][1]), DASH_FULL * PLAYER_DECAY, atol=TOL)


def test_a_dash_from_above_top_speed_is_clipped_to_the_speed_cap():
  env = field()
  # Stored 0.45 m/cycle (as noise can leave it) + 0.6 is clipped to 1.0; from rest a dash only
  # tends to 1.0 (1 − 0.4^n), and the transcription must agree all along.
  server = setup(env, [[0.0, 0.0], [5.0, 5.0]], vel=[[0, 0], [0.45, 0.0]])
  trace = run(env, server, [act(5, p0=(DASH, 1.0))] * 20)
  moved = np.diff([5.0] + [pos[1, 0] for pos, _, _ in trace])
  np.testing.assert_allclose(moved, PLAYER_SPEED_MAX, atol=TOL)
  assert np.hypot(*trace[-1][1][1]) == pytest.approx(PLAYER_SPEED_MAX * PLAYER_DECAY, abs=TOL)


def test_a_backward_dash():
  env = field()
  h = math.radians(-120.0)
  server = setup(env, [[0.0, 0.0], [5.0, 5.0]], heading=[h])
  trace = run(env, server, [act(5, p0=(DASH, -1.0))] * 5 + [act(5, p0=(DASH, -0.5))] * 15)
  along = [(pos[1] - [5.0, 5.0]) @ [math.cos(h), math.sin(h)] for pos, _, _ in trace]
  np.testing.assert_allclose(along[:5], -np.array(
      rolled(0.0, PLAYER_DECAY, 5, DASH_FULL, 5, PLAYER_SPEED_MAX)), atol=TOL)
  np.testing.assert_allclose(trace[-1][2][0], h, atol=TOL)   # backward: the heading stays


@pytest.mark.parametrize("speed,moment,expected_deg", [
    (0.0, 1.0, 180.0), (0.0, 0.5, 90.0), (0.0, -0.25, -45.0),
    (0.2, 0.5, 90.0 / (1 + 5 * 0.2)), (0.2, -1.0, -180.0 / 2),
    (0.4, 1.0, 180.0 / 3), (0.4, 0.5, 90.0 / 3)])
def test_turns_are_slowed_by_the_stored_speed(speed, moment, expected_deg):
  env = field()
  server = setup(env, [[0.0, 0.0], [5.0, 5.0]], vel=[[0, 0], [0.6 * speed, -0.8 * speed]],
                 heading=[0.3])
  trace = run(env, server, [act(5, p0=(TURN, 0.0, moment))] * 20)
  turned = math.degrees(wrap(trace[0][2][0] - 0.3))
  assert (turned - expected_deg + 180) % 360 - 180 == pytest.approx(0.0, abs=1e-7)


def test_turning_while_coasting_and_dashing():
  env = field()
  server = setup(env, [[0.0, 0.0], [5.0, 5.0]], vel=[[0, 0], [0.3, 0.2]])
  actions = [act(5, p0=(DASH, 1.0)), act(5, p0=(TURN, 0.0, 0.4)), act(5, p0=(DASH, 0.8)),
             act(5, p0=(TURN, 0.0, -1.0)), act(5, p0=(DASH, -0.3)),
             act(5, p0=(TURN, 0.0, 0.1))] * 4
  run(env, server, actions)


def test_the_neck_turns_with_any_command_and_stays_within_90_degrees():
  env = field()
  server = setup(env, [[0.0, 0.0], [5.0, 5.0]], neck=[0.2])
  actions = [act(5, p0=(TURN, 0.0, 0.5, 0.3)), act(5, p0=(DASH, 1.0, 0.0, 0.3)),
             act(5, p0=(NONE, 0.0, 0.0, 0.3)), act(5, p0=(TURN, 0.0, -0.3, -1.0)),
             act(5, p0=(KICK, 1.0, 0.0, 0.1))] * 4
  run(env, server, actions)
  assert abs(env.physics.necks()[0]) <= math.pi / 2 + TOL
  # Three +54° neck turns from 0.2 rad reach the 90° stop.
  env2 = field()
  server2 = setup(env2, [[0.0, 0.0], [5.0, 5.0]], neck=[0.2])
  run(env2, server2, [act(5, p0=(NONE, 0.0, 0.0, 0.3))] * 3)
  assert env2.physics.necks()[0] == pytest.approx(math.pi / 2, abs=TOL)


def test_two_players_running_into_each_other():
  env = field()
  # 1.6 m apart head on, both dash at power 40: 0.24 m, then 0.336 m, so they meet in cycle 2.
  server = setup(env, [[0.0, 0.0], [-0.8, 5.0], [0.8, 5.0]], heading=[0.0, math.pi])
  trace = run(env, server, [act(5, p0=(DASH, 0.4), p1=(DASH, 0.4))] * 20)
  gaps = [np.hypot(*(pos[1] - pos[2])) for pos, _, _ in trace]
  assert gaps[0] == pytest.approx(1.12, abs=TOL)
  np.testing.assert_allclose(gaps[1:], 0.6, atol=TOL)     # split to touching, every cycle
  # Both bounce: each stored velocity 0.336·0.4 along its heading, × −0.1.
  np.testing.assert_allclose(trace[1][1][1], [-0.01344, 0.0], atol=TOL)
  np.testing.assert_allclose(trace[1][1][2], [0.01344, 0.0], atol=TOL)
  # Pushing evenly, the pair stays put at ±0.3 m.
  np.testing.assert_allclose(trace[-1][0][1:3, 0], [-0.3, 0.3], atol=TOL)


def test_two_players_at_full_dash_swap_sides_as_only_end_positions_count():
  env = field()
  # Split to ±0.3 m in cycle 1, each then moves 0.6 − 0.024 = 0.576 m and ends past the other:
  # the split then pushes each on to the other's side.
  server = setup(env, [[0.0, 0.0], [-0.8, 5.0], [0.8, 5.0]], heading=[0.0, math.pi])
  trace = run(env, server, [act(5, p0=(DASH, 1.0), p1=(DASH, 1.0))] * 20)
  np.testing.assert_allclose(trace[0][0][1:3, 0], [-0.3, 0.3], atol=TOL)
  np.testing.assert_allclose(trace[1][0][1:3, 0], [0.3, -0.3], atol=TOL)
  assert trace[-1][0][1][0] > 10 and trace[-1][0][2][0] < -10


def test_two_players_meeting_off_line_are_split_sideways_and_slide_past():
  env = field()
  server = setup(env, [[0.0, 0.0], [-0.8, 5.0], [0.8, 5.2]], heading=[0.0, math.pi])
  trace = run(env, server, [act(5, p0=(DASH, 1.0), p1=(DASH, 1.0))] * 20)
  assert np.hypot(*(trace[0][0][1] - trace[0][0][2])) == pytest.approx(0.6, abs=TOL)
  assert trace[-1][0][1][0] > 10 and trace[-1][0][2][0] < -10





def test_a_taker_runs_into_a_standing_keeper_stops_dead_then_pushes_him():
  env = field()
  # Taker 0 (player 3) runs flat out (stored 0.4 m/cycle) at keeper 0, standing 1.2 m ahead.
  server = setup(env, [[0.0, 30.0], [11.2, 5.0], [60, 60], [50, 60], [10.0, 5.0]],
                 vel=[[0, 0], [0, 0], [0, 0], [0, 0], [0.4, 0.0]], heading=[0, 0, 0, 0])
  trace = run(env, server, [act(5, p3=(DASH, 1.0))] * 20)
  # Cycle 1: the taker moves 1.0 m to 0.2 m from the keeper's centre; the pair is split to
  # 0.3 m either side of the midpoint 11.1, and the taker's stored 0.4 becomes −0.04.
  np.testing.assert_allclose(trace[0][0][4], [10.8, 5.0], atol=TOL)
  np.testing.assert_allclose(trace[0][0][1], [11.4, 5.0], atol=TOL)
  np.testing.assert_allclose(trace[0][1][4], [-0.1 * 0.4 * 1.0, 0.0], atol=TOL)
  np.testing.assert_allclose(trace[0][1][1], [0.0, 0.0], atol=TOL)
  # Dashing on, the taker moves a_n = 0.6 − 0.04·a_(n−1), and the split moves both by a_n / 2;
  # the keeper's own velocity stays 0.  So the push tends to 0.3 / 1.04 = 0.2885 m/cycle, and the
  # error shrinks by 0.04 a cycle: below 0.3·0.04^4 < 1e-5 from the fifth cycle on.
  keeper_x = [pos[1, 0] for pos, _, _ in trace]
  push = np.diff(keeper_x)
  np.testing.assert_allclose(push[4:], 0.3 / 1.04, atol=1e-5)
  assert 0.28 < push[-1] < 0.30
  gap = [pos[1, 0] - pos[4, 0] for pos, _, _ in trace]
  np.testing.assert_allclose(gap, 0.6, atol=TOL)


def test_a_ball_kicked_into_a_player_bounces_back():
  env = field()
  # Kicked from 0.5 m (f = 1 − 0.25·0.115/0.7), the ball is at 3.089 then 5.523 m; keeper 1
  # at (5.7, 0.1) is hit in cycle 2.
  server = setup(env, [[0.5, 0.0], [0.0, 0.0], [5.7, 0.1]])
  trace = run(env, server, [act(5, p0=(KICK, 1.0, 0.0))] + idle_for(5, 19))
  ball, keeper = trace[1][0][0], trace[1][0][2]
  assert np.hypot(*(ball - keeper)) == pytest.approx(TOUCH, abs=TOL)
  assert trace[1][1][0][0] < 0                        # the ball's velocity × −0.1
  assert server.collided == [] and env.physics.collisions == 0   # later cycles: apart
  assert trace[1][0][2][0] > 5.7                      # the keeper was pushed


def test_a_ball_passes_through_a_player_between_two_cycles():
  env = field()
  # The ball is at 3.085 m after one cycle and 5.623 m after two; a keeper at 4.35 m is
  # 1.27 m from both end positions, so nothing collides although the path crosses him.
  server = setup(env, [[TOUCH, 0.0], [0.0, 0.0], [4.35, 0.0]])
  trace = run(env, server, [act(5, p0=(KICK, 1.0, 0.0))] + idle_for(5, 9))
  moved = [pos[0, 0] - TOUCH for pos, _, _ in trace]
  np.testing.assert_allclose(moved[:4], rolled(KICK_FULL, BALL_DECAY, 4), atol=TOL)
  np.testing.assert_allclose(trace[-1][0][2], [4.35, 0.0], atol=0)


@pytest.mark.parametrize("distance,moves", [(1.08, True), (1.085, True), (1.0851, False),
                                            (1.5, False)])
def test_a_kick_out_of_reach_does_nothing(distance, moves):
  env = field()
  server = setup(env, [[0.0, distance], [0.0, 0.0]], heading=[math.pi / 2])
  trace = run(env, server, [act(5, p0=(KICK, 1.0, 0.0))] * 3 + idle_for(5, 5))
  assert (np.hypot(*trace[0][1][0]) > 1.0) == moves
  if not moves:
    np.testing.assert_array_equal(trace[-1][0][0], [0.0, distance])


def test_a_negative_kick_kicks_opposite():
  env = field()
  # Ball at the left of a body facing +x; power −1 at direction −90° sends it to +y, as
  # power +1 at +90° does.
  start = [[0.0, 0.5], [0.0, 0.0]]
  server = setup(env, start)
  negative = run(env, server, [act(5, p0=(KICK, -1.0, -0.5))] + idle_for(5, 9))
  env2 = field()
  server2 = setup(env2, start)
  positive = run(env2, server2, [act(5, p0=(KICK, 1.0, 0.5))] + idle_for(5, 9))
  for (p, v, _), (q, w, _) in zip(negative, positive):
    np.testing.assert_allclose(p, q, atol=TOL)
    np.testing.assert_allclose(v, w, atol=TOL)
  np.testing.assert_allclose(negative[0][0][0], [0.0, 0.5 + KICK_FULL * kick_factor(0.5, 90)],
                             atol=TOL)


def test_two_kicks_add_up_before_the_clip():
  env = field()
  # Two keepers either side kick the ball the same way: twice a full kick's f is clipped to the
  # ball's top speed.
  server = setup(env, [[0.0, 0.0], [-0.5, 0.0], [0.5, 0.0]], heading=[0.0, math.pi])
  trace = run(env, server, [act(5, p0=(KICK, 1.0, 0.5), p1=(KICK, 1.0, -0.5))] + idle_for(5, 5))
  np.testing.assert_allclose(trace[0][1][0], [0.0, BALL_SPEED_MAX * BALL_DECAY], atol=TOL)


def test_three_bodies_a_split_pair_is_not_split_again():
  """Keeper 1 overlaps keeper 0; split apart in the first pass, he overlaps keeper 2, whom he
  then pushes in the second.  The server leaves the first pair 2·EPS over touching, so the
  second pass splits only keepers 1 and 2.  Split to exactly r_a + r_b, the first pair reads
  as overlapping by rounding in the second pass (1e-16 short), is split again, and keeper 1
  moves only half as far: that rule (no EPS, no widening: ours before) ends 0.7 mm from the
  server's here (and more than 1e-9 from it in 7% of 19,096 random crowds of 3 to 5 players
  that collide, by up to 6 cm)."""
  env = field()
  server = setup(env, [[60.0, 80.0], [0.0, 0.0], [0.36, 0.02], [0.96, 0.02]])
  touching = copy.deepcopy(server)
  touching.eps, touching.widen_steps = 0.0, 0
  run(env, server, [act(5)])
  assert server.collided == [1, 2, 3]
  touching.cycle(act(5))
  parted = max(math.dist(p, q) for p, q in zip(touching.pos, server.pos))
  assert 5e-4 < parted < 1e-3, parted


def test_a_crowd_of_overlaps_is_split_like_the_server():
  env = field(keepers=5, takers=4)
  rng = np.random.default_rng(0)
  pos = rng.uniform(-1.0, 1.0, (10, 2))
  vel = np.vstack([[0.5, -0.3], rng.uniform(-0.3, 0.3, (9, 2))])
  server = setup(env, pos, vel, heading=rng.uniform(-3, 3, 9))
  run(env, server, [act(9, **{f"p{i}": (DASH, 1.0) for i in range(9)})] * 20)


def random_action(rng, server):
  """Random commands, biased to kick when the ball is in reach and to use full power."""
  players = len(server.heading)
  action = tasks.no_op(players)
  for i in range(players):
    reach = math.hypot(server.pos[0][0] - server.pos[i + 1][0],
                       server.pos[0][1] - server.pos[i + 1][1]) <= KICKABLE
    action["command"][i] = KICK if reach and rng.random() < 0.6 else rng.integers(0, 4)
    for key in ("power", "direction", "neck"):
      action[key][i] = rng.choice([-1.0, 1.0]) if rng.random() < 0.2 else rng.uniform(-1, 1)
  return action


@pytest.mark.parametrize("seed", range(6))
def test_random_states_and_commands_match_the_transcription(seed):
  """Random states and commands, each cycle from the env's own state (see `outcomes`)."""
  rng = np.random.default_rng(seed)
  keepers, takers = int(rng.integers(2, 6)), int(rng.integers(1, 5))
  env = field(keepers, takers)
  n = keepers + takers
  kicks = collisions = borderline = 0
  for _ in range(8):
    # Start apart (a ball inside a player would not be a server state), crowded.
    while True:
      pos = rng.uniform(-1.0, 1.0, (n + 1, 2)) * 0.8 * math.sqrt(n + 1)
      d = np.hypot(*(pos[:, None] - pos[None]).transpose(2, 0, 1))
      reach = np.full((n + 1, n + 1), 0.6)
      reach[0, :] = reach[:, 0] = TOUCH
      if (d[np.triu_indices(n + 1, 1)] >= reach[np.triu_indices(n + 1, 1)]).all():
        break
    vel = np.vstack([rng.uniform(-1.8, 1.8, (1, 2)), rng.uniform(-0.28, 0.28, (n, 2))])
    setup(env, pos, vel, rng.uniform(-math.pi, math.pi, n),
          rng.uniform(-math.pi / 2, math.pi / 2, n))
    for _ in range(20):
      server = Server.of(env)
      action = random_action(rng, server)
      kicks += sum(1 for i in range(n) if action["command"][i] == KICK and math.hypot(
          server.pos[0][0] - server.pos[i + 1][0], server.pos[0][1] - server.pos[i + 1][1])
                   <= KICKABLE)
      env.task.referee.reset()
      assert not env.step(action).last()
      touching, apart = outcomes(server, action)
      if not same(touching, apart):
        borderline += 1                  # ill-conditioned: either reading could be computed
        continue
      assert_same(env, touching)
      collisions += bool(touching.collided)
  assert kicks >= 3 and collisions >= 5          # the fuzz reached kicks and collisions
  assert borderline <= 20                        # of 160 cycles
