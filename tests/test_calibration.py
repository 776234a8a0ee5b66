"""Physics calibrated to the soccer server, measured in the simulator (noise off unless noted)."""

import math

import numpy as np
import pytest

from conftest import DASH, KICK, TURN, command, idle, place
from keepaway_mj import params, server, tasks


def speed(v):
  return float(np.hypot(*v))


def far_apart(players):
  """Player positions far from the origin and from each other on a 100 m region."""
  return np.array([[-40.0 + 8.0 * i, 40.0] for i in range(players)])


@pytest.fixture
def big_env():
  """A noise-free task on a 100 m region, the ball at the origin and the players far away."""
  env = tasks.load(noise=False, seed=0, region=100.0)
  env.reset()
  n = env.task.players
  place(env, np.vstack([[0.0, 0.0], far_apart(n)]), np.zeros((n + 1, 2)), np.zeros(n),
        np.zeros(n))
  return env


@pytest.mark.parametrize("body, index, start, cycles", [
    (params.BALL, 0, [1.0, 0.5], 10), (params.PLAYER, 3, [0.0, -0.9], 5)], ids=["ball", "player"])
def test_a_free_body_keeps_its_decay_of_its_speed_each_cycle(big_env, body, index, start, cycles):
  env = big_env
  velocities = np.zeros((6, 2))
  velocities[index] = start
  place(env, velocities=velocities)
  speeds = [speed(env.physics.velocities()[index])]
  for _ in range(cycles):
    env.step(idle(env))
    speeds.append(speed(env.physics.velocities()[index]))
  np.testing.assert_allclose(np.array(speeds[1:]) / speeds[:-1], body.decay, rtol=1e-9)


def test_a_full_dash_tends_to_1_m_per_cycle_and_the_stored_speed_to_0_4(big_env):
  env = big_env
  place(env, headings=[math.radians(53.0), 0, 0, 0, 0])
  speeds, moved = [], []
  for _ in range(12):
    before = env.physics.positions()[1].copy()
    env.step(command(env, 0, DASH, 1.0))
    speeds.append(speed(env.physics.velocities()[1]))
    moved.append(np.hypot(*(env.physics.positions()[1] - before)))
  a, d = params.DASH_ACCEL_FULL, params.PLAYER.decay
  expected = [min(a * (1 - d ** k) / (1 - d), params.PLAYER.speed_max)          # 1 − 0.4^k
              for k in range(1, 13)]
  np.testing.assert_allclose(moved, expected, rtol=1e-9)
  np.testing.assert_allclose(speeds, d * np.array(expected), rtol=1e-9)


def test_stored_velocities_above_the_cap_are_not_clipped_without_an_acceleration(big_env):
  env = big_env
  velocities = np.zeros((6, 2))
  velocities[0] = [0.0, 3.5]             # above the ball's top speed
  velocities[5] = [1.5, 0.0]             # above the player's
  assert 3.5 > params.BALL.speed_max and 1.5 > params.PLAYER.speed_max
  place(env, velocities=velocities)
  env.step(idle(env))
  v = env.physics.velocities()
  assert speed(v[0]) == pytest.approx(3.5 * params.BALL.decay, rel=1e-9)
  assert speed(v[5]) == pytest.approx(1.5 * params.PLAYER.decay, rel=1e-9)
  # With an acceleration the speed is clipped: a dash from 1.5 m/cycle ends at 1.0 · 0.4.
  place(env, velocities=velocities)
  env.step(command(env, 4, DASH, 1.0))
  assert speed(env.physics.velocities()[5]) == pytest.approx(0.4, rel=1e-9)


def kick_from(env, distance, angle_deg, power=1.0):
  """Puts keeper_0 at the origin facing +x, the ball at (distance, angle), kicks it outward;
  returns the ball's speed after the acceleration (stored / decay)."""
  angle = np.radians(angle_deg)
  positions = env.physics.positions()
  positions[1] = 0.0
  positions[0] = distance * np.array([np.cos(angle), np.sin(angle)])
  place(env, positions, np.zeros((6, 2)), np.zeros(5))
  env.step(command(env, 0, KICK, power, angle_deg / 180.0))
  return speed(env.physics.velocities()[0]) / params.BALL.decay


def kick_factor(distance, angle_deg):
  """The reference sheet's kick effectiveness f, with params' numbers."""
  k = params.KICK
  gap = max(distance - params.TOUCH, 0.0)
  return 1 - k.dir_weight * abs(angle_deg) / 180 - k.dist_weight * gap / k.kickable_margin


def test_kickable_radius_is_1_085_m(big_env):
  reach = params.KICKABLE_RADIUS
  assert kick_from(big_env, reach - 0.005, 0.0) > 1.0
  assert kick_from(big_env, reach, 0.0) == pytest.approx(
      params.KICK_ACCEL_FULL * kick_factor(reach, 0.0))          # 2.7 · 0.75
  assert kick_from(big_env, reach + 1e-4, 0.0) == 0.0


@pytest.mark.parametrize("distance,angle_deg", [
    (0.40, 0.0), (params.KICKABLE_RADIUS, 0.0), (0.735, 90.0), (0.735, -90.0), (1.08, 179.0),
    (0.50, 45.0)])
def test_kick_factor_depends_on_angle_and_gap(big_env, distance, angle_deg):
  # The ball lies `angle_deg` off the heading and is kicked away, so its speed is 2.7·power·f.
  full = params.KICK_ACCEL_FULL * kick_factor(distance, angle_deg)
  assert kick_from(big_env, distance, angle_deg) == pytest.approx(full, rel=1e-9)
  assert kick_from(big_env, distance, angle_deg, power=0.5) == pytest.approx(0.5 * full, rel=1e-9)


def test_kick_caps_the_ball_at_2_7_m_per_cycle(big_env):
  env = big_env
  positions = env.physics.positions()
  positions[0] = [0.0, 0.0]
  positions[1] = [-0.5, 0.0]
  velocities = np.zeros((6, 2))
  velocities[0] = [2.0, 0.0]
  place(env, positions, velocities, np.zeros(5))
  env.step(command(env, 0, KICK, 1.0))
  assert speed(env.physics.velocities()[0]) == pytest.approx(
      params.BALL.speed_max * params.BALL.decay, rel=1e-9)


def test_a_full_kick_from_rest_rolls_the_whole_decay_series():
  # The server rolls a·(1 − d^n)/(1 − d) after n cycles (a = 2.7 m/cycle, d = 0.94), 45 m in
  # the limit.
  a, d = params.KICK_ACCEL_FULL, params.BALL.decay
  env = tasks.load(noise=False, seed=0, region=200.0)
  env.reset()
  positions = np.vstack([[-90.0, 0.0], [-90.385, 0.0], [[80.0, 80.0 - 3 * i] for i in range(4)]])
  place(env, positions, np.zeros((6, 2)), np.zeros(5))
  env.step(command(env, 0, KICK, 1.0))
  for _ in range(399):
    env.step(idle(env))
  rolled = env.physics.positions()[0, 0] + 90.0
  assert rolled == pytest.approx(a * (1 - d ** 400) / (1 - d), abs=1e-9)
  assert rolled == pytest.approx(a / (1 - d), abs=1e-6)


@pytest.mark.parametrize("speed_m,turn,expected_deg", [(0.0, 0.5, 90.0), (0.0, -1.0, -180.0),
                                                       (0.4, 1.0, 60.0), (0.2, -0.5, -45.0)])
def test_turning_is_slowed_by_speed(big_env, speed_m, turn, expected_deg):
  env = big_env
  velocities = np.zeros((6, 2))
  velocities[2] = [0.0, speed_m]
  place(env, velocities=velocities, headings=np.zeros(5))
  env.step(command(env, 1, TURN, 0.0, turn))
  turned = np.degrees(env.physics.headings()[1])
  assert (turned - expected_deg + 180) % 360 - 180 == pytest.approx(0.0, abs=1e-9)


def test_kick_effectiveness_kernel_matches_the_reference_formula():
  for d, deg in [(0.385, 0), (1.085, 180), (0.7, 30)]:
    expected = 1 - 0.25 * deg / 180 - 0.25 * (d - 0.385) / 0.7
    assert server.kick_effectiveness(d, np.radians(deg), 0.385, 0.7, 0.25, 0.25) == (
        pytest.approx(expected))


def noisy_env(seed):
  env = tasks.load(noise=True, seed=seed, region=100.0)
  env.reset()
  return env


def check_uniform(samples, bound):
  """Samples (N, k) are independent uniform draws in [−bound, bound] per column."""
  samples = np.asarray(samples).reshape(len(samples), -1)
  n = len(samples)
  assert np.all(np.abs(samples) <= bound * (1 + 1e-9))
  sd = bound / np.sqrt(3)                                   # the s.d. of U(−a, a)
  np.testing.assert_allclose(samples.mean(axis=0), 0.0, atol=4 * sd / np.sqrt(n))
  np.testing.assert_allclose(samples.std(axis=0), sd, rtol=0.05)
  assert np.abs(samples).max() > 0.98 * bound               # it fills the interval
  for column in samples.T:                                  # flat: ten bins of ~n/10 each
    counts = np.histogram(column, bins=10, range=(-bound, bound))[0]
    assert counts.min() > 0.75 * n / 10 and counts.max() < 1.25 * n / 10
  if samples.shape[1] == 2:
    assert abs(np.corrcoef(samples.T)[0, 1]) < 0.06         # components are independent


def check_polar(samples, bound):
  """Samples (N, 2) are rcssserver's movement noise (`MPObject::noise`, polar since v12):
  length uniform in [0, bound], angle uniform.  (The server's game log shows it: see
  scripts/noise_residuals.py.)"""
  samples = np.asarray(samples)
  length = np.hypot(*samples.T) / bound
  angle = np.arctan2(samples[:, 1], samples[:, 0])
  assert np.all(length <= 1 + 1e-9)
  check_uniform(2 * length[:, None] - 1, 1.0)
  check_uniform(angle[:, None] / np.pi, 1.0)


@pytest.mark.parametrize("obj,body,start", [(0, params.BALL, [2.0, 0.0]),
                                            (2, params.PLAYER, [0.3, -0.4])])
def test_movement_noise_is_polar_within_r_times_speed(obj, body, start):
  rand, decay = body.rand, body.decay
  env = noisy_env(3)
  positions = np.vstack([[0.0, 0.0], far_apart(5)])
  start = np.array(start)
  samples = []
  for _ in range(4000):
    velocities = np.zeros((6, 2))
    velocities[obj] = start
    place(env, positions, velocities)
    env.step(idle(env))
    samples.append(env.physics.velocities()[obj] / decay - start)
  check_polar(samples, rand * np.hypot(*start))


def test_dash_noise_is_polar_within_0_1_times_the_new_speed():
  # From rest a full dash gives 0.6 m/cycle along the body, then noise of length up to 0.06.
  env = noisy_env(4)
  positions = np.vstack([[0.0, 0.0], far_apart(5)])
  h = math.radians(30.0)
  samples = []
  for _ in range(4000):
    place(env, positions, np.zeros((6, 2)), [h, 0, 0, 0, 0])
    env.step(command(env, 0, DASH, 1.0))
    samples.append(env.physics.velocities()[1] / params.PLAYER.decay
                   - params.DASH_ACCEL_FULL * np.array([np.cos(h), np.sin(h)]))
  check_polar(samples, params.PLAYER.rand * params.DASH_ACCEL_FULL)


@pytest.mark.parametrize("stored,moment,mean_deg", [(0.0, 0.5, 90.0), (0.2, 1.0, 90.0),
                                                    (0.0, -0.25, -45.0)])
def test_turn_noise_is_1_plus_u_with_u_uniform_within_0_1(stored, moment, mean_deg):
  # At rest a 90° moment turns (1 + u)·90° in [81°, 99°]; at 0.2 m/cycle 180° is halved.
  env = noisy_env(5)
  positions = np.vstack([[0.0, 0.0], far_apart(5)])
  velocities = np.zeros((6, 2))
  velocities[1] = [stored, 0.0]
  turned = []
  for _ in range(4000):
    place(env, positions, velocities, np.zeros(5))
    env.step(command(env, 0, TURN, 0.0, moment))
    turned.append(np.degrees(env.physics.headings()[0]))
  turned = np.array(turned)
  assert np.all(np.abs(turned - mean_deg) <= abs(mean_deg) * 0.1 + 1e-9)
  check_uniform(turned - mean_deg, abs(mean_deg) * 0.1)


def test_noise_false_turns_all_noise_off():
  env = tasks.load(noise=False, seed=3, region=100.0)
  env.reset()
  positions = np.vstack([[0.0, 0.0], far_apart(5)])
  velocities = np.zeros((6, 2))
  velocities[0] = [1.0, 0.0]
  velocities[1:] = [0.3, 0.2]
  place(env, positions, velocities, np.zeros(5))
  action = idle(env)
  action["command"][:] = TURN
  action["direction"][:] = 0.5
  env.step(action)
  np.testing.assert_allclose(env.physics.velocities()[0], [params.BALL.decay, 0.0], rtol=1e-9,
                             atol=1e-12)
  np.testing.assert_allclose(env.physics.velocities()[1:],
                             [[0.3 * params.PLAYER.decay, 0.2 * params.PLAYER.decay]] * 5, rtol=1e-9)
  np.testing.assert_allclose(env.physics.headings(), np.pi / 2 / (
      1 + params.TURN.inertia_moment * np.hypot(0.3, 0.2)))


def test_speed_caps_hold_in_a_crowd_with_noise():
  """11 v 11 on 8 m with random commands.

  Per cycle, the speed before the noise is at most speed_max if the object was accelerated (the
  clip), else its stored speed S from the last cycle.  Noise adds a vector of length at most
  r·|v|, so |v| grows by at most a factor 1 + r; the decay and the collision's × −0.1 only
  shrink it.  So S_new ≤ decay·(1 + r)·max(speed_max, S_old).  For a player decay·(1 + r) =
  0.44 < 1, so from rest S ≤ 0.4·1.0·(1 + 0.1) = 0.44 every cycle; for the ball 0.94·
  (1 + 0.05) = 0.987 < 1 as well, so S ≤ 0.94·2.7·(1 + 0.05) after a kick and at all times.
  """
  env = tasks.load(keepers=11, takers=11, region=8.0, noise=True, seed=8)
  rng = np.random.default_rng(8)
  n = env.task.players
  ball, player = params.BALL, params.PLAYER
  player_bound = player.decay * player.speed_max * (1 + player.rand)
  ball_factor = ball.decay * (1 + ball.rand)
  env.reset()
  stored = np.zeros(n + 1)
  fastest_player, resets, kicked = 0.0, 0, 0
  for _ in range(3000):
    action = {"command": rng.choice([DASH, DASH, TURN, KICK], n),
              "power": rng.choice([-1.0, 1.0, 0.5], n), "direction": rng.uniform(-1, 1, n),
              "neck": rng.uniform(-1, 1, n)}
    kicked += bool(((action["command"] == KICK)
                    & (np.hypot(*(env.physics.positions()[1:] - env.physics.positions()[0]).T)
                       <= params.KICKABLE_RADIUS)).any())
    step = env.step(action)
    s = np.hypot(*env.physics.velocities().T)
    if step.first():
      resets += 1
      np.testing.assert_array_equal(s, 0.0)
    else:
      assert np.all(s[1:] <= player_bound + 1e-12)
      assert s[0] <= ball_factor * max(ball.speed_max, stored[0]) + 1e-12
    stored = s
    fastest_player = max(fastest_player, s[1:].max())
  assert fastest_player > player.decay * player.speed_max      # noise pushed players past it
  assert resets > 10 and kicked > 100
