"""Vision: the cone on body + neck, the 3 m rule, quantisation, the see period, and full vision."""

import math
import pathlib

import numpy as np
import pytest

from conftest import KICK, TURN, idle, place
from keepaway_mj import tasks
from keepaway_mj.play.runner import Recorder, Runner
from keepaway_mj.tasks.vision import (FullVision, LimitedVision, QuantisedVision, quantise_distance,
                                      see_schedule)

ROOT = pathlib.Path(__file__).resolve().parents[1]


def quantised(d):
  return np.array([quantise_distance(x) for x in np.ravel(d)])


def first_see(positions, headings, velocities=None, necks=None, vision=LimitedVision):
  """The observation of a see every agent gets as the episode starts (at reset only those whose
  see clock falls on that cycle see)."""
  positions = np.asarray(positions, float)
  velocities = np.zeros_like(positions) if velocities is None else np.asarray(velocities, float)
  headings = np.asarray(headings, float)
  necks = np.zeros_like(headings) if necks is None else np.asarray(necks, float)
  v = vision(len(positions) - 1)
  obs = v.reset(np.random.default_rng(0), positions, velocities, headings, necks)
  if not isinstance(v, LimitedVision):      # full vision: everyone sees every cycle
    return obs
  return v._see(0, np.ones(len(positions) - 1, bool), positions, velocities, headings, necks)


def at(deg, r=8.0):
  return r * np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])


def test_behind_beyond_3_m_is_unseen_but_2_m_behind_is_seen():
  # Agent 0 at the origin faces +x; ball 4 m behind it, agent 1 2 m behind it.
  obs = first_see([[-4.0, 0.0], [0.0, 0.0], [-2.0, 0.0], [9.0, 0.5]], [0.0, 0.0, 0.0])
  assert not obs["visible"][0, 0]
  assert np.isinf(obs["age"][0, 0])
  assert obs["visible"][0, 2]
  assert obs["visible"][0, 3]                       # 9 m ahead, inside the cone
  assert obs["visible"][0, 1] and obs["age"][0, 1] == 0   # its own slot, exact


def test_the_cone_is_90_degrees_wide():
  obs = first_see([at(44.0), [0.0, 0.0], at(-46.0), at(-44.0)], [0.0, 3.0, 3.0])
  assert obs["visible"][0].tolist() == [True, True, False, True]


def test_the_cone_follows_body_plus_neck():
  # The ball 60° off the body: unseen with the neck straight, seen with it turned 30° toward it,
  # unseen with it turned 30° away; a body turned to 30° with the neck back at −30° sees 0°.
  positions = [at(60.0), [0.0, 0.0], [20.0, 20.0]]
  assert not first_see(positions, [0.0, 0.0], necks=[0.0, 0.0])["visible"][0, 0]
  assert first_see(positions, [0.0, 0.0], necks=[math.radians(30), 0.0])["visible"][0, 0]
  assert not first_see(positions, [0.0, 0.0], necks=[math.radians(-30), 0.0])["visible"][0, 0]
  obs = first_see([at(0.0), [0.0, 0.0], at(-50.0)], [math.radians(30), 0.0],
                  necks=[math.radians(-30), 0.0])
  assert obs["visible"][0].tolist() == [True, True, False]


def test_the_neck_turned_by_a_command_moves_the_cone():
  env = tasks.load("keepaway_3v2_limited", noise=False, seed=7)
  env.reset()
  positions = np.array([at(60.0), [0.0, 0.0], [-9, 9], [9, -9], [-9, -9], [9, 9.5]])
  place(env, positions, np.zeros((6, 2)), np.zeros(5), np.zeros(5))
  seen_straight = [env.step(idle(env)).observation["visible"][0, 0] for _ in range(3)]
  action = idle(env)
  action["neck"][0] = 30.0 / 180.0
  env.step(action)
  assert env.physics.necks()[0] == pytest.approx(math.radians(30))
  seen_turned = [env.step(idle(env)).observation["visible"][0, 0] for _ in range(3)]
  assert not any(seen_straight) and sum(seen_turned) == 2     # two sees in three cycles


def test_quantised_vision_sees_all_round_but_quantised():
  positions = [at(180.0, 8.0), [0.0, 0.0], at(100.0, 12.3), at(-60.0, 20.7)]
  limited = first_see(positions, [0.0, 1.0, 2.0])
  obs = first_see(positions, [0.0, 1.0, 2.0], vision=QuantisedVision)
  assert not limited["visible"][0, 0] and not limited["visible"][0, 2]
  assert obs["visible"].all()
  for j, (deg, r) in zip((0, 2, 3), ((180.0, 8.0), (100.0, 12.3), (-60.0, 20.7))):
    seen = obs["position"][0, j]
    assert np.hypot(*seen) == pytest.approx(quantise_distance(r), abs=1e-9)
    assert not np.allclose(seen, positions[j], atol=1e-3)     # not exact


def test_quantised_vision_sees_only_on_its_schedule():
  """Keeper 1 sees on its schedule; a see that the server sends after the think of its cycle
  (`late_schedule`) reports the state of the cycle before, one cycle old."""
  env = tasks.load("keepaway_3v2_quantised", noise=False, seed=9)
  env.reset()
  schedule, late = env.task._vision._schedule, env.task._vision._late
  positions = np.array([[5.0, 0.0], [0.0, 0.0], [-9, 9], [9, -9], [-9, -9], [9, 9.5]])
  velocities = np.zeros((6, 2))
  velocities[0] = [0.0, 0.5]                         # the ball moves: stale copies differ
  place(env, positions, velocities, [np.pi, 0, 0, 0, 0])
  last, seen_at, ball_before = None, None, env.physics.positions()[0].copy()
  kinds = set()
  for cycle in range(1, 31):
    obs = env.step(idle(env)).observation
    ball = env.physics.positions()[0].copy()
    sees = schedule[cycle % 3]
    np.testing.assert_array_equal(obs["visible"][:, 0], sees)
    if sees[0]:
      stale = late[cycle % 3, 0]
      kinds.add("late" if stale else "fresh")
      then = ball_before if stale else ball
      assert np.hypot(*(obs["position"][0, 0] - then)) < 0.06 * np.hypot(*then) + 0.05
      assert obs["age"][0, 0] == (1 if stale else 0)
      seen_at = cycle - stale
    else:
      np.testing.assert_array_equal(obs["position"][0, 0], last)
      assert obs["age"][0, 0] == cycle - seen_at
    last, ball_before = obs["position"][0, 0].copy(), ball
  assert kinds == {"fresh", "late"}


def test_the_keepers_get_half_their_sees_late_and_the_takers_none():
  """The server's synch-mode timing as the framework's players met it in our harness (their
  message logs, 4 runs): each keeper's sees come fresh, not at all and late in turn, each
  taker's fresh, fresh and not at all; every player still sees twice in three cycles."""
  for seed in range(5):
    env = tasks.load("keepaway_3v2_quantised", seed=seed)
    env.reset()
    schedule, late = env.task._vision._schedule, env.task._vision._late
    assert (schedule.sum(0) == 2).all()
    np.testing.assert_array_equal(late.sum(0), [1, 1, 1, 0, 0])
    assert not (late & ~schedule).any()


def test_each_team_shares_one_see_clock_the_takers_after_the_keepers_as_in_the_server():
  """The see timing of the server's own game (the see-replay extract: 10 episodes, message
  logs): every keeper's sees come in the same cycles, every taker's in the same cycles, and
  the two teams' interleave one way only.  Ours must give that joint pattern, started
  anywhere in the three cycles, at every reset."""
  from keepaway_mj.experiments import see_replay
  data = see_replay.load(ROOT / "tests" / "data" / "server_quantised_hand2005_sees.npz")
  server = see_replay.see_clocks(data, min_cycles=100)    # one clock a player, all game
  assert len({tuple(server[:, k]) for k in range(3)}) == 1     # the keepers share one
  assert len({tuple(server[:, k]) for k in (3, 4)}) == 1       # and the takers another
  starts = set()
  env = tasks.load("keepaway_3v2_quantised", seed=11)
  for _ in range(30):
    env.reset()
    v = env.task._vision
    ours = np.where(v._late, 2, v._schedule.astype(int))
    assert see_replay.clock_rotations(ours) == see_replay.clock_rotations(server), (ours, server)
    starts.add(tuple(ours[:, 0]))
  assert len(starts) == 3                    # the clocks start anywhere relative to the reset


def test_quantisation_error_grows_with_distance():
  rng = np.random.default_rng(1)
  errors = {}
  for lo, hi in ((1, 3), (5, 8), (12, 16), (20, 28)):
    d = rng.uniform(lo, hi, 5000)
    errors[lo] = np.abs(quantised(d) - d).mean()
  assert errors[1] < errors[5] < errors[12] < errors[20]
  # ln(d) is rounded to 0.1, so the relative error is at most about e^0.05 − 1 ≈ 5%.
  d = np.linspace(4, 28, 1000)
  assert np.max(np.abs(quantised(d) / d - 1)) < 0.06


def test_the_quantisation_formula():
  # d' = round(exp(round(ln d, 0.1)), 0.1)
  for d in (0.7, 2.2, 5.5, 9.87, 14.2, 27.0):
    expected = round(math.exp(round(math.log(d) / 0.1) * 0.1) / 0.1) * 0.1
    assert quantise_distance(d) == pytest.approx(expected, abs=1e-12)


def test_perceived_positions_carry_that_error():
  rng = np.random.default_rng(2)
  near, far = [], []
  for _ in range(300):
    r_near, r_far = rng.uniform(3.5, 5), rng.uniform(18, 25)
    a, b = rng.uniform(-0.7, 0.7, 2)
    positions = [[r_near * np.cos(a), r_near * np.sin(a)], [0.0, 0.0],
                 [r_far * np.cos(b), r_far * np.sin(b)]]
    obs = first_see(positions, [0.0, np.pi])
    near.append(np.hypot(*(obs["position"][0, 0] - positions[0])))
    far.append(np.hypot(*(obs["position"][0, 2] - positions[2])))
  assert np.mean(far) > 3 * np.mean(near)
  assert np.mean(near) > 0


def test_directions_are_rounded_to_one_degree_from_body_plus_neck():
  r = 10.0
  positions = [[r * np.cos(np.radians(10.3)), r * np.sin(np.radians(10.3))], [0.0, 0.0],
               [20.0, 20.0]]
  obs = first_see(positions, [0.0, 0.0])
  seen = obs["position"][0, 0]
  assert np.degrees(np.arctan2(seen[1], seen[0])) == pytest.approx(10.0, abs=1e-9)
  # Seen from a body at 0.25° and a neck at 0.5°, 10.3° is 9.55° off, rounded to 10°: 10.75°.
  obs = first_see(positions, [math.radians(0.25), 0.0], necks=[math.radians(0.5), 0.0])
  seen = obs["position"][0, 0]
  assert np.degrees(np.arctan2(seen[1], seen[0])) == pytest.approx(10.75, abs=1e-9)


@pytest.mark.parametrize("name", ["keepaway_3v2_limited", "keepaway_3v2_quantised"])
def test_sees_come_every_1_5_cycles_on_average(name):
  for phase in (0, 50, 100):
    schedule = see_schedule(np.array([phase]))
    assert schedule.sum() == 2                  # two sees in every three cycles
  env = tasks.load(name, noise=False, seed=7)
  env.reset()
  # Everyone within 3 m of everyone, so each see shows every object.
  positions = np.array([[0.0, 0.0], [1.2, 0], [-1.2, 0], [0, 1.2], [0, -1.2], [0.9, 0.9]])
  place(env, positions, np.zeros((6, 2)))
  sees = np.zeros(5)
  cycles = 300
  for _ in range(cycles):
    obs = env.step(idle(env)).observation
    sees += obs["visible"][:, 0]
  np.testing.assert_allclose(cycles / sees, 1.5, atol=0.01)


def test_unseen_objects_keep_their_last_perception_and_age():
  env = tasks.load("keepaway_3v2_limited", noise=False, seed=7)
  env.reset()
  positions = np.array([[0.0, 0.0], [1.2, 0], [-1.2, 0], [0, 1.2], [0, -1.2], [0.9, 0.9]])
  place(env, positions, np.zeros((6, 2)))
  for _ in range(3):
    obs = env.step(idle(env)).observation
  # Keeper 0 turns its back on the ball and walks away: the ball drops out of sight.
  place(env, headings=[np.pi, 0, 0, 0, 0])
  positions[1] = [-8.0, 0.0]
  place(env, positions)
  last = obs["position"][0, 0].copy()
  ages = []
  for _ in range(6):
    obs = env.step(idle(env)).observation
    ages.append(obs["age"][0, 0])
  assert ages == sorted(ages) and ages[-1] >= 5
  np.testing.assert_allclose(obs["position"][0, 0], last)


def test_full_vision_is_exact_every_cycle():
  env = tasks.load(seed=3)
  env.reset()
  rng = np.random.default_rng(0)
  for _ in range(20):
    action = {"command": rng.integers(0, 4, 5), "power": rng.uniform(-1, 1, 5),
              "direction": rng.uniform(-1, 1, 5), "neck": rng.uniform(-1, 1, 5)}
    obs = env.step(action).observation
    p = env.physics
    # (physics.state() and velocities() round qvel·Δt·decay differently, by an ulp.)
    for agent in range(5):
      np.testing.assert_array_equal(obs["position"][agent], p.positions())
      np.testing.assert_allclose(obs["velocity"][agent], p.velocities(), rtol=0, atol=1e-15)
    assert obs["visible"].all() and not obs["age"].any()
    np.testing.assert_array_equal(obs["self_position"], p.positions()[1:])
    np.testing.assert_allclose(obs["self_velocity"], p.velocities()[1:], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(obs["self_heading"], p.headings())
    np.testing.assert_array_equal(obs["self_neck"], p.necks())


def test_the_observation_reports_stored_velocities():
  env = tasks.load(seed=3, noise=False)
  env.reset()
  place(env, np.vstack([[0.0, 0.0], [[-8.0 + 4 * i, 8.0] for i in range(5)]]), np.zeros((6, 2)),
        np.zeros(5))
  action = idle(env)
  action["command"][0] = 1
  action["power"][0] = 1.0
  obs = env.step(action).observation
  np.testing.assert_allclose(obs["self_velocity"][0], [0.24, 0.0], atol=1e-12)  # 0.6 · 0.4


@pytest.mark.parametrize("name", list(tasks.TASKS))
def test_observation_spec_describes_the_observation_exactly(name):
  env = tasks.load(name, seed=0)
  spec = env.observation_spec()
  turn = idle(env)
  turn["command"][:] = TURN
  turn["direction"][:] = 0.3
  turn["neck"][:] = 0.2
  for step in [env.reset(), env.step(idle(env)), env.step(turn)]:
    assert list(step.observation) == list(spec)
    for key, value in step.observation.items():
      assert value.shape == spec[key].shape and value.dtype == spec[key].dtype, key
  agents = env.task.players
  assert spec["position"].shape == (agents, agents + 1, 2)
  assert spec["self_neck"].shape == (agents,)


def test_other_players_body_directions_are_seen_rounded_to_a_degree_of_the_view():
  """The see's facing direction (read by HoldBall): relative to the viewer's body + neck and
  rounded to 1°, as every direction is; exact with full vision and in the agent's own slot."""
  positions = [at(180.0, 8.0), [0.0, 0.0], at(100.0, 12.3), at(-60.0, 20.7)]
  headings, necks = [0.3, 1.2345, -2.5], [0.2, 0.0, 0.0]
  obs = first_see(positions, headings, necks=necks, vision=QuantisedVision)
  view = 0.3 + 0.2
  for j, h in ((2, 1.2345), (3, -2.5)):
    rel = math.remainder(h - view, 2 * math.pi)
    expected = round(math.degrees(rel)) * math.pi / 180.0 + view
    assert obs["heading"][0, j] == pytest.approx(expected, abs=1e-12)
    assert obs["heading"][0, j] != pytest.approx(h, abs=1e-4)
  assert obs["heading"][0, 1] == 0.3
  full = first_see(positions, headings, necks=necks, vision=FullVision)
  np.testing.assert_array_equal(full["heading"][:, 1:], np.tile(headings, (3, 1)))


def test_a_seen_velocity_is_the_servers_quantised_report():
  """The server's see (QuantizeObservation::calcVel) gives the velocity relative to the seer,
  as d_q·round(v_r / d, 0.02) and round(deg(v_t / d), 0.1); the framework turns it back along
  the seen direction and adds its own velocity.  Seer at the origin moving (0.2, 0), the ball
  10 m ahead moving (0.93, 0.5): v_r / d = 0.073 → 0.08, v_t / d = 2.865° → 2.9°; d_q = 10.0."""
  positions = [[10.0, 0.0], [0.0, 0.0], [-6.0, 7.0]]
  velocities = [[0.93, 0.5], [0.2, 0.0], [0.0, 0.0]]
  obs = first_see(positions, [0.0, 0.0], velocities=velocities, vision=QuantisedVision)
  dq = quantise_distance(10.0)
  assert dq == pytest.approx(10.0, abs=1e-12)
  expected = [0.2 + dq * 0.08, dq * math.radians(2.9)]
  np.testing.assert_allclose(obs["velocity"][0, 0], expected, rtol=0, atol=1e-12)
  # Not the true velocity scaled by d_q / d (1.0 here), which this vision gave before 0.3.0.
  assert abs(obs["velocity"][0, 0, 0] - 0.93) > 0.05
  # The seer's own slot is exact.
  np.testing.assert_array_equal(obs["velocity"][0, 1], [0.2, 0.0])


def test_sense_body_counts_only_the_kicks_the_server_carries_out():
  """`self_kicks` is sense_body's kick count: a kick of a ball in reach counts, one of a ball
  out of reach is a fault (`Player::kick`) and does not; a new episode counts from 0."""
  env = tasks.load("keepaway_3v2_quantised", noise=False, seed=4)
  env.reset()
  positions = np.array([[0.8, 0.0], [0.0, 0.0], [-9, 9], [9, -9], [-9, -9], [9, 9.5]])
  place(env, positions, np.zeros((6, 2)), np.zeros(5), np.zeros(5))
  kick = idle(env)
  kick["command"][[0, 1]] = KICK         # keeper 1 reaches the ball, keeper 2 does not
  kick["power"][[0, 1]] = 0.5
  obs = env.step(kick).observation
  np.testing.assert_array_equal(obs["self_kicks"], [1, 0, 0, 0, 0])
  obs = env.step(kick).observation       # the ball is now out of keeper 1's reach too
  assert obs["self_kicks"][0] == 1 and np.hypot(*env.physics.positions()[0]) > 1.085
  np.testing.assert_array_equal(env.reset().observation["self_kicks"], np.zeros(5))


# The server's Always Hold (quantised vision, build 922b3eef376644bd, 600 episodes of
# server/run.py --policy hold --game-log, 2026-12-24): a keeper first has the ball kickable
# 5.60 cycles after the referee's reset.  Giving every player a see at the reset, ours took
# 4.68; with the reset's blind first cycle alone, 5.34.
SERVER_FIRST_KICKABLE = 5.60


def test_at_the_reset_only_players_whose_see_falls_on_its_boundary_see():
  env = tasks.load(seed=3, vision="quantised")
  blind = np.array([~env.reset().observation["visible"][:, 0] for _ in range(600)])
  # Before any episode has ended: keepers see at the reset only when their see falls on the
  # boundary (1 in 3; their mid-cycle sees come after the think), takers also when their
  # mid-cycle see comes before it (2 in 3).  The others know nothing yet: the referee's
  # message wiped their beliefs.
  assert abs(blind[:, :3].mean() - 2 / 3) < 0.04 and abs(blind[:, 3:].mean() - 1 / 3) < 0.05


class Trail(Recorder):
  """The true ball and players after every cycle of the episode being played."""

  def __init__(self):
    self.positions = []

  def on_cycle(self, runner):
    self.positions.append(runner.env.physics.positions().copy())


def hold_team(env, seed=3):
  from keepaway_mj import seeding
  from keepaway_mj.decisions import policies
  from keepaway_mj.decisions.policy_space import Team
  t = env.task
  return Team(t.keepers, t.takers, t.config["region"],
              policies.make("hold", t.keepers, t.takers, seed=seeding.derive(seed, "policy")))


def test_a_see_sent_after_the_old_episodes_last_think_shows_the_old_field():
  env = tasks.load(seed=3, vision="quantised")
  team, late_seen = hold_team(env), 0
  for _ in range(12):
    trail = Trail()
    Runner(env, team, [trail]).run(1)        # the task and the team carry on between runners
    old = trail.positions[-2]                # the state a cycle before the episode's end
    obs = env.reset().observation
    new = env.physics.positions()
    for i in range(env.task.players):
      if not obs["visible"][i, 0]:
        continue
      seen = obs["position"][i, 0]
      if obs["age"][i, 0] == 1.0:          # the late see: the old field, the seer placed there
        late_seen += 1
        assert np.hypot(*(seen - old[0])) <= 0.06 * np.hypot(*(old[0] - old[i + 1])) + 0.1
        np.testing.assert_allclose(obs["position"][i, i + 1], old[i + 1])
      else:
        assert obs["age"][i, 0] == 0.0
        assert np.hypot(*(seen - new[0])) <= 0.06 * np.hypot(*(new[0] - new[i + 1])) + 0.1
  assert late_seen >= 5


class FirstKickable(Recorder):
  """The cycle of each episode at which a keeper first has the ball within reach."""

  def __init__(self):
    self.cycles, self._done = [], False

  def on_cycle(self, runner):
    p = runner.env.physics.positions()
    if not self._done and (np.hypot(*(p[1:4] - p[0]).T) < 1.085).any():
      self.cycles.append(runner.task.cycle)
      self._done = True

  def on_episode_end(self, runner, end):
    self._done = False


def test_keepers_reach_the_ball_after_the_reset_as_late_as_the_servers():
  env = tasks.load(seed=3, vision="quantised")
  first = FirstKickable()
  Runner(env, hold_team(env), [first]).run(500)
  assert len(first.cycles) == 500
  assert abs(np.mean(first.cycles) - SERVER_FIRST_KICKABLE) < 0.25, np.mean(first.cycles)
