"""Skills in constructed situations (noise off unless noted)."""

import math

import numpy as np
import pytest

from conftest import idle, place
from keepaway_mj import params, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.skills import HOLD, constants
from keepaway_mj.skills.getopen import congestion, get_open, pass_blocked
from keepaway_mj.skills.gotoball import ball_after, intercept
from keepaway_mj.skills.passball import pass_ball

C = constants.make(20.0)


def reach(t, v0=0.0):
  """Metres a full dash covers in t cycles, summed cycle by cycle from the model's dynamics."""
  total, v = 0.0, v0
  for _ in range(t):
    # A cycle starting at v covers V + (v − V)·step (damping within the cycle).
    total += C.player_speed + (v - C.player_speed) * C.player_step
    v = C.player_decay * v + C.dash_accel_full
  return total


def test_ball_prediction_matches_the_simulated_ball():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  positions = np.vstack([[-5.0, 2.0], [[-9.0 + 4 * i, 9.0] for i in range(5)]])
  velocities = np.zeros((6, 2))
  velocities[0] = [1.8, -0.6]
  place(env, positions, velocities)
  for t in range(1, 8):
    env.step(idle(env))
    expected = ball_after(-5.0, 2.0, 1.8, -0.6, t, C)
    np.testing.assert_allclose(env.physics.positions()[0], expected, atol=1e-9)


@pytest.mark.parametrize("me,ball_v", [((10.0, 5.0), (2.0, 0.0)), ((-3.0, -6.0), (0.5, 1.5)),
                                       ((0.5, 0.5), (0.0, 0.0)), ((8.0, -1.0), (-2.5, 0.3))])
def test_interception_is_reachable_in_time_and_no_earlier_point_is(me, ball_v):
  t, x, y = intercept(me[0], me[1], 0.0, 0.0, 0.0, 0.0, ball_v[0], ball_v[1], C)
  assert t <= C.intercept_horizon
  slack = C.kickable_radius - 0.1
  assert math.hypot(x - me[0], y - me[1]) <= reach(t) + slack + 1e-9
  for earlier in range(t):
    bx, by = ball_after(0.0, 0.0, ball_v[0], ball_v[1], earlier, C)
    assert math.hypot(bx - me[0], by - me[1]) > reach(earlier) + slack


def test_a_full_dash_does_get_there_in_time():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  me = np.array([6.0, 4.0])
  t, x, y = intercept(me[0], me[1], 0.0, 0.0, 0.0, 0.0, 1.5, 0.0, C)
  positions = np.vstack([[-9.0, -9.0], me, [[-9.0 + 4 * i, 9.0] for i in range(4)]])
  place(env, positions, np.zeros((6, 2)))
  action = idle(env)
  action[0, :2] = (np.array([x, y]) - me) / np.hypot(*(np.array([x, y]) - me))
  for _ in range(t):
    env.step(action)
  assert np.hypot(*(env.physics.positions()[1] - [x, y])) <= C.kickable_radius - 0.1 + 1e-6


def play_pass(env, passer_pos, ball_pos, target, heading=0.0):
  """Keeper 0 passes to `target` with PassBall until the ball leaves it; returns kicks, speeds."""
  positions = np.vstack([ball_pos, passer_pos, [[-9.0 + 4 * i, 9.5] for i in range(4)]])
  place(env, positions, np.zeros((6, 2)), np.full(5, heading))
  kicks, speeds, xs = 0, [], []
  for _ in range(60):
    pos, vel, head = env.physics.state()
    action = idle(env)
    if np.hypot(*(pos[0] - pos[1])) <= params.KICKABLE_RADIUS:
      kx, ky, _ = pass_ball(pos[1, 0], pos[1, 1], head[0], pos[0, 0], pos[0, 1], vel[0, 0],
                            vel[0, 1], target[0], target[1], C)
      action[0, 2:4] = kx, ky
      kicks += np.hypot(kx, ky) > 1e-6
    env.step(action)
    speeds.append(np.hypot(*env.physics.velocities()[0]))
    xs.append(env.physics.positions()[0].copy())
  return kicks, np.array(speeds), np.array(xs)


def arrival_speed(xs, speeds, target):
  """Ball speed where the ball passes closest to the target."""
  return speeds[np.argmin(np.linalg.norm(xs - target, axis=1))]


@pytest.mark.parametrize("distance", [6.0, 10.0, 15.0])
def test_a_pass_arrives_at_about_1_2_m_per_cycle(distance):
  env = tasks.load(noise=False, seed=0, region=40.0)
  env.reset()
  target = np.array([distance, 0.0])
  kicks, speeds, xs = play_pass(env, [0.0, 0.0], [0.7, 0.0], target)
  assert kicks == 1
  assert np.min(np.linalg.norm(xs - target, axis=1)) < 0.8
  assert arrival_speed(xs, speeds, target) == pytest.approx(1.2, abs=0.1)


def test_a_pass_behind_the_passer_takes_several_kicks_and_still_arrives():
  env = tasks.load(noise=False, seed=0, region=40.0)
  env.reset()
  target = np.array([-10.0, 0.0])                # the ball is on the far side of the passer
  kicks, speeds, xs = play_pass(env, [0.0, 0.0], [0.7, 0.0], target)
  assert kicks >= 2
  assert np.min(np.linalg.norm(xs - target, axis=1)) < 1.0
  assert arrival_speed(xs, speeds, target) == pytest.approx(1.2, abs=0.2)


def test_getopen_never_picks_a_blocked_point_while_an_open_one_exists():
  rng = np.random.default_rng(4)
  half, n = C.getopen_half_span, C.getopen_grid
  grid = [(-half + 2 * half * a / (n - 1), -half + 2 * half * b / (n - 1))
          for a in range(n) for b in range(n)]
  centre_fallbacks = 0
  for _ in range(300):
    pos = rng.uniform(-10, 10, (6, 2))
    origin = rng.uniform(-8, 8, 2)
    me = 2
    x, y = get_open(me, pos, origin[0], origin[1], 4, C)
    open_points = [p for p in grid if not pass_blocked(origin[0], origin[1], p[0], p[1], pos, 4, C)]
    if open_points:
      assert not pass_blocked(origin[0], origin[1], x, y, pos, 4, C)
      best = min(open_points, key=lambda p: congestion(p[0], p[1], pos, me))
      assert (x, y) == pytest.approx(best)
    else:
      assert (x, y) == (0.0, 0.0)
      centre_fallbacks += 1
  assert centre_fallbacks < 300


def test_pass_cone_geometry():
  pos = np.zeros((6, 2))
  pos[4:] = [[5.0, 1.0], [50.0, 50.0]]           # a taker 5 m along, 1 m off the line
  assert pass_blocked(0.0, 0.0, 10.0, 0.0, pos, 4, C)        # 1 < 0.3·5
  pos[4] = [5.0, 2.0]
  assert not pass_blocked(0.0, 0.0, 10.0, 0.0, pos, 4, C)    # 2 > 0.3·5
  pos[4] = [12.0, 0.0]
  assert not pass_blocked(0.0, 0.0, 10.0, 0.0, pos, 4, C)    # beyond the receiver


def test_holdball_keeps_the_ball_from_one_chasing_taker():
  env = tasks.load(keepers=2, takers=1, noise=True, seed=3)
  env.reset()
  team = Team(2, 1, 20.0, policies.Hold(2, 1))
  positions = np.array([[0.8, 0.0], [0.0, 0.0], [8.0, 8.0], [-4.0, 0.0]])
  place(env, positions, np.zeros((4, 2)), np.zeros(3))
  step = env.step(idle(env))
  held = 0
  for _ in range(30):
    pos = env.physics.positions()
    if np.hypot(*(pos[0] - pos[1])) > params.KICKABLE_RADIUS or step.last():
      break
    held += 1
    step = env.step(team.act(step.observation, env.task.cycle)[0])
  assert held == 30, f"kept the ball only {held} cycles"
  assert env.task.referee.taken_counter < 4


def test_takers_never_both_hold_the_ball():
  env = tasks.load(seed=8)
  team = Team(3, 2, 20.0, policies.make("hand", 3, 2, seed=0))
  cycles = both_in_range = 0
  for _ in range(20):
    step = env.reset()
    team.reset()
    while not step.last():
      commands, _ = team.act(step.observation, env.task.cycle)
      assert np.sum(team.modes[3:] == HOLD) <= 1
      step = env.step(commands)
      pos = env.physics.positions()
      both_in_range += np.all(np.hypot(*(pos[4:] - pos[0]).T) <= params.KICKABLE_RADIUS)
      cycles += 1
  # The second taker backs off: both stand on the ball in under 2% of cycles.
  assert both_in_range < 0.02 * cycles
