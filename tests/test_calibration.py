"""Physics calibrated to the soccer server, measured in the simulator (noise off unless noted)."""

import numpy as np
import pytest

from conftest import idle, place
from keepaway_mj import params, tasks
from keepaway_mj.tasks import actuation


def speed(v):
  return float(np.hypot(*v))


def test_ball_decays_by_0_94_per_cycle(quiet_env):
  env = quiet_env
  velocities = np.zeros((6, 2))
  velocities[0] = [1.0, 0.5]
  place(env, velocities=velocities)
  speeds = [speed(env.physics.velocities()[0])]
  for _ in range(10):
    env.step(idle(env))
    speeds.append(speed(env.physics.velocities()[0]))
  np.testing.assert_allclose(np.array(speeds[1:]) / speeds[:-1], params.BALL.decay, rtol=1e-9)


def test_player_decays_by_0_4_per_cycle(quiet_env):
  env = quiet_env
  velocities = np.zeros((6, 2))
  velocities[3] = [0.0, -0.9]
  place(env, velocities=velocities)
  speeds = [speed(env.physics.velocities()[3])]
  for _ in range(5):
    env.step(idle(env))
    speeds.append(speed(env.physics.velocities()[3]))
  np.testing.assert_allclose(np.array(speeds[1:]) / speeds[:-1], params.PLAYER.decay, rtol=1e-9)


def test_full_dash_accelerates_0_6_and_settles_at_1_m_per_cycle():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  positions = np.array([[9.0, 9.0], [-9.0, 0.0], [-9, -5], [-9, 5], [5, -9], [5, 9]], float)
  place(env, positions, np.zeros((6, 2)))
  action = idle(env)
  action[0, :2] = [0.6, 0.8]             # norm 1: full power, diagonal
  speeds, moved = [], []
  for _ in range(12):
    before = env.physics.positions()[1].copy()
    env.step(action)
    speeds.append(speed(env.physics.velocities()[1]))
    moved.append(np.hypot(*(env.physics.positions()[1] - before)))
  expected = [0.0]
  for _ in range(12):
    expected.append(params.PLAYER.decay * expected[-1] + 0.6)
  np.testing.assert_allclose(speeds, expected[1:], rtol=1e-9)
  assert speeds[0] == pytest.approx(0.6, rel=1e-9)
  assert speeds[-1] == pytest.approx(1.0, abs=1e-4)
  # Settled, a full dash covers the server's 1 m per cycle.
  assert moved[-1] == pytest.approx(1.0, abs=1e-3)


def test_a_longer_dash_vector_is_a_full_dash(quiet_env):
  env = quiet_env
  action = idle(env)
  action[1, :2] = [1.0, 1.0]
  env.step(action)
  assert speed(env.physics.velocities()[2]) == pytest.approx(0.6, rel=1e-9)


def test_speed_caps(quiet_env):
  env = quiet_env
  velocities = np.zeros((6, 2))
  velocities[0] = [0.0, 4.0]             # above the ball's 2.7 m/cycle
  velocities[5] = [3.0, 0.0]             # above the player's 1.0 m/cycle
  place(env, velocities=velocities)
  env.step(idle(env))
  v = env.physics.velocities()
  assert speed(v[0]) == pytest.approx(params.BALL.speed_max * params.BALL.decay, rel=1e-9)
  assert speed(v[5]) == pytest.approx(params.PLAYER.speed_max * params.PLAYER.decay, rel=1e-9)


def kick_from(env, distance, angle_deg, power=1.0):
  """Puts keeper_0 at the origin facing +x, the ball at (distance, angle), kicks it outward."""
  angle = np.radians(angle_deg)
  positions = env.physics.positions()
  positions[0] = 0.0
  positions[1] = distance * np.array([-np.cos(angle), -np.sin(angle)])
  place(env, positions, np.zeros((6, 2)), np.zeros(5))
  action = idle(env)
  action[0, 2:4] = power * np.array([np.cos(angle), np.sin(angle)])
  env.step(action)
  return speed(env.physics.velocities()[0]) / params.BALL.decay


def test_kickable_radius_is_1_085_m(quiet_env):
  assert kick_from(quiet_env, 1.08, 0.0) > 1.0
  assert kick_from(quiet_env, 1.09, 0.0) == 0.0


@pytest.mark.parametrize("distance,angle_deg,factor", [
    (0.40, 0.0, 1 - 0.25 * 0.015 / 0.7),
    (1.085, 0.0, 0.75),
    (0.735, 90.0, 1 - 0.125 - 0.125),
    (0.735, -90.0, 0.75),
    (1.085, 180.0, 0.5),
    (0.50, 45.0, 1 - 0.25 * 45 / 180 - 0.25 * 0.115 / 0.7),
])
def test_kick_factor_depends_on_angle_and_gap(quiet_env, distance, angle_deg, factor):
  # The ball is at `angle_deg` from the heading, so ball speed = 2.7 · power · f.
  assert kick_from(quiet_env, distance, angle_deg) == pytest.approx(2.7 * factor, rel=1e-9)
  assert kick_from(quiet_env, distance, angle_deg, power=0.5) == pytest.approx(
      1.35 * factor, rel=1e-9)


def test_kick_caps_the_ball_at_2_7_m_per_cycle(quiet_env):
  env = quiet_env
  positions = env.physics.positions()
  positions[0] = [0.0, 0.0]
  positions[1] = [-0.5, 0.0]
  velocities = np.zeros((6, 2))
  velocities[0] = [2.0, 0.0]
  place(env, positions, velocities, np.zeros(5))
  action = idle(env)
  action[0, 2:4] = [1.0, 0.0]
  env.step(action)
  assert speed(env.physics.velocities()[0]) == pytest.approx(2.7 * params.BALL.decay, rel=1e-9)


def test_a_full_kick_from_rest_rolls_about_45_m():
  # The server rolls 2.7 / (1 − 0.94) = 45 m; MuJoCo decays within the cycle too, so the
  # ball covers Σ dt·27·q^i with q = 0.94^(1/10): 43.5 m (README, "Differences").
  gap = 0.001
  f = 1 - 0.25 * gap / 0.7
  q = params.BALL.decay ** (1 / params.TIMING.substeps)
  distance = params.TIMING.timestep_s * 27.0 * f * q / (1 - q)
  env = tasks.load(noise=False, seed=0, region=100.0)
  env.reset()
  positions = np.vstack([[-45.0, 0.0], [-45.386, 0.0], [[40.0, 40.0 - 3 * i] for i in range(4)]])
  place(env, positions, np.zeros((6, 2)), np.zeros(5))
  action = idle(env)
  action[0, 2:4] = [1.0, 0.0]
  env.step(action)
  for _ in range(400):
    env.step(idle(env))
  rolled = env.physics.positions()[0, 0] + 45.0
  assert rolled == pytest.approx(distance, rel=1e-6)
  assert rolled == pytest.approx(45.0, rel=0.04)


@pytest.mark.parametrize("speed_m,turn,expected_deg", [(0.0, 0.5, 90.0), (0.0, -1.0, -180.0),
                                                       (0.4, 1.0, 60.0), (0.2, -0.5, -45.0)])
def test_turning_is_slowed_by_speed(quiet_env, speed_m, turn, expected_deg):
  env = quiet_env
  velocities = np.zeros((6, 2))
  velocities[2] = [speed_m, 0.0]
  place(env, velocities=velocities, headings=np.zeros(5))
  action = idle(env)
  action[1, 4] = turn
  env.step(action)
  turned = np.degrees(env.physics.headings()[1])
  assert (turned - expected_deg + 180) % 360 - 180 == pytest.approx(0.0, abs=1e-9)


def test_kick_effectiveness_kernel_matches_the_reference_formula():
  c = actuation.CONSTANTS
  for d, deg in [(0.385, 0), (1.085, 180), (0.7, 30)]:
    expected = 1 - 0.25 * deg / 180 - 0.25 * (d - 0.385) / 0.7
    assert actuation.kick_effectiveness(d, np.radians(deg), c) == pytest.approx(expected)


@pytest.mark.parametrize("obj,rand,decay,start", [(0, 0.05, 0.94, [2.0, 0.0]),
                                                  (2, 0.1, 0.4, [0.3, -0.4])])
def test_movement_noise_is_uniform_within_r_times_speed(obj, rand, decay, start):
  env = tasks.load(noise=True, seed=3)
  env.reset()
  positions = np.vstack([[0.0, 0.0], [[-9.0 + 4 * i, 9.0] for i in range(5)]])
  start = np.array(start)
  bound = rand * np.hypot(*start)
  samples = []
  for _ in range(4000):
    velocities = np.zeros((6, 2))
    velocities[obj] = start
    place(env, positions, velocities)
    env.step(idle(env))
    samples.append(env.physics.velocities()[obj] / decay - start)
  samples = np.array(samples)
  assert np.all(np.abs(samples) <= bound * (1 + 1e-9))
  sd = bound / np.sqrt(3)                                   # the s.d. of U(−a, a)
  np.testing.assert_allclose(samples.mean(axis=0), 0.0, atol=4 * sd / np.sqrt(len(samples)))
  np.testing.assert_allclose(samples.std(axis=0), sd, rtol=0.05)
  assert np.abs(samples).max() > 0.98 * bound               # it fills the interval
  assert abs(np.corrcoef(samples.T)[0, 1]) < 0.06           # components are independent


def test_noise_false_turns_all_noise_off():
  env = tasks.load(noise=False, seed=3)
  env.reset()
  velocities = np.zeros((6, 2))
  velocities[0] = [1.0, 0.0]
  velocities[1:] = [0.3, 0.2]
  place(env, velocities=velocities)
  env.step(idle(env))
  np.testing.assert_allclose(env.physics.velocities()[0], [0.94, 0.0], rtol=1e-9, atol=1e-12)
