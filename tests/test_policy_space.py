"""Figure 2: decision steps only with the ball, and one decision per (multi-kick) pass."""

import math

import numpy as np

from conftest import DASH, KICK, TURN, idle, place
from keepaway_mj import params, server, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policies import DecisionPolicy
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Recorder, Runner
from keepaway_mj.skills import GETOPEN, GOTOBALL, motion


class AlwaysPass(DecisionPolicy):
  def __init__(self):
    self.calls = []

  def decide(self, state, forward, cycle):
    self.calls.append((forward, cycle))
    return 1


class Possession(Recorder):
  """Checks every decision against the true state: the deciding forward has the ball kickable."""

  def __init__(self):
    self.decisions = 0

  def on_decision(self, runner, decision):
    pos = runner.env.physics.positions()
    assert np.hypot(*(pos[decision.forward + 1] - pos[0])) <= params.KICKABLE_RADIUS
    self.decisions += 1


def test_decision_steps_happen_only_when_a_forward_has_the_ball():
  for name in ("hand", "random"):
    env = tasks.load(seed=5)
    check = Possession()
    Runner(env, Team(3, 2, 20.0, policies.make(name, 3, 2, seed=1)), [check]).run(10)
    assert check.decisions > 20


def placed(env, positions, headings):
  """The task with the true state overwritten, stepped once so the observation shows it."""
  env.reset()
  place(env, positions, np.zeros_like(positions), headings, np.zeros(len(headings)))
  return env.step(idle(env))


def test_a_multi_kick_pass_is_one_decision():
  env = tasks.load(noise=False, seed=0)
  policy = AlwaysPass()
  team = Team(3, 2, 20.0, policy)
  # The ball lies 1 m off keeper 0's left side, where a kick has f ≈ 0.66: a 14.5 m pass
  # from there would need about 118% of full power (over the 105% allowed), so the pass
  # first kicks the ball in front of the body and sends it with a second kick.
  distance, F = 14.5, params.FRAMEWORK
  f = server.kick_effectiveness(1.0, math.pi / 2, params.TOUCH, params.KICK.kickable_margin,
                                params.KICK.dir_weight, params.KICK.dist_weight)
  start = motion.kick_speed_to_travel(math.hypot(distance, 1.0), F.pass_arrival_speed,
                                     params.BALL.decay)
  assert start / (params.KICK_ACCEL_FULL * f) > F.pass_power_margin
  positions = np.array([[-5.0, 1.0], [-5.0, 0.0], [-5.0 + distance, 0.0], [9.0, 9.0],
                        [9.0, -9.0], [9.5, -8.0]])
  step = placed(env, positions, np.zeros(5))
  team.reset()
  kicks = 0
  while len(policy.calls) < 2:
    for forward in team.plan(step.observation):
      team.carry_out(forward, policy.decide(team.states[forward], forward, env.task.cycle))
    action = team.send()
    kicks += action["command"][0] == KICK and action["power"][0] > 0
    step = env.step(action)
    assert not step.last()
  forwards = [f for f, _ in policy.calls]
  assert forwards[:2] == [0, 1]               # one decision by the passer, then the receiver's
  assert kicks >= 2
  assert env.physics.positions()[0, 0] > 3.0   # the ball went to keeper 1


def test_a_pass_under_way_follows_the_teammate_ranked_kth_now():
  # KeepawayPlayer::keeperWithBall follows a pass through by its action number, and
  # interpretKeeperAction ranks the teammates again each cycle: Pass(1) decided toward
  # keeper 1 goes to keeper 2 if keeper 2 is the nearer by the second kick.
  env = tasks.load(noise=False, seed=0)
  policy = AlwaysPass()
  team = Team(3, 2, 20.0, policy)
  positions = np.array([[-5.0, 1.0], [-5.0, 0.0], [9.5, 0.0], [9.5, -9.5], [-9.0, 9.0],
                        [9.0, 9.0]])
  step = placed(env, positions, np.zeros(5))
  team.reset()
  for forward in team.plan(step.observation):
    team.carry_out(forward, policy.decide(team.states[forward], forward, env.task.cycle))
  assert team.pass_rank[0] == 1 and team.teammates[0, 0] == 2     # keeper 1, 14.5 m away
  moved = env.physics.positions().copy()
  moved[3] = [7.0, -6.5]                                           # keeper 2 now 13.6 m away
  place(env, moved)
  step = env.step(team.send())
  kicks = 1
  while np.hypot(*(env.physics.positions()[0] - env.physics.positions()[1])) <= params.KICKABLE_RADIUS:
    assert team.plan(step.observation) == []                       # no new decision
    action = team.send()
    kicks += action["command"][0] == KICK
    step = env.step(action)
    assert kicks < 5 and not step.last()
  assert kicks >= 2
  pos, vel = env.physics.positions(), env.physics.velocities()
  to_2 = math.atan2(pos[3, 1] - pos[0, 1], pos[3, 0] - pos[0, 0])
  assert abs(math.remainder(math.atan2(vel[0, 1], vel[0, 0]) - to_2, 2 * math.pi)) < math.radians(5)


def test_one_forward_goes_to_the_ball_and_the_others_get_open():
  env = tasks.load(noise=False, seed=0)
  team = Team(3, 2, 20.0, policies.Hold(3, 2))
  positions = np.array([[0.0, 0.0], [3.0, 0.0], [-6.0, 0.0], [0.0, 8.0], [9.0, 9.0],
                        [9.0, -9.0]])
  step = placed(env, positions, np.zeros(5))
  team.reset()
  assert team.plan(step.observation) == []
  assert team.modes[:3].tolist() == [GOTOBALL, GETOPEN, GETOPEN]
  assert team.modes[3:].tolist() == [GOTOBALL, GOTOBALL]
  # One body command each: the ball-goer turns to the ball or runs at it.
  action = team.send()
  assert action["command"][0] in (DASH, TURN)


def test_a_policy_returning_a_bad_action_is_reported():
  class Bad(DecisionPolicy):
    def decide(self, state, forward, cycle):
      return 7

  env = tasks.load(seed=0)
  try:
    Runner(env, Team(3, 2, 20.0, Bad())).run(1)
  except ValueError as e:
    assert "Bad" in str(e) and "7" in str(e)
  else:
    raise AssertionError("a bad action must raise")


def _kick_out_of_reach(counted: bool, collided: bool = False):
  """Keeper 1 sent a kick last cycle; sense_body now counts it or not, and shows it stopped
  where it believed itself moving, the ball beside it (a collision it feels) or not.
  Returns keeper 1's action this cycle and how its believed ball moved."""
  env = tasks.load(seed=3, noise=False, vision="quantised")
  first = env.reset()
  team = Team(3, 2, 20.0, AlwaysPass())
  team.reset()
  team.plan(first.observation)
  m, w = team.memory[0], team.world
  m["command"][0], m["kicks_seen"][0] = KICK, 0.0
  w.kicked[0, :2] = (0.5, 0.0)              # the kick's ball acceleration (as the see replay
  observation = dict(first.observation)     # hands it: applied whatever the belief's reach)
  observation["self_kicks"] = np.array([1.0 if counted else 0.0, 0, 0, 0, 0])
  observation["visible"] = observation["visible"].copy()
  observation["visible"][:, 0] = False      # no see of the ball this cycle
  observation["age"] = observation["age"].copy()
  observation["age"][:, 0] = 1.0
  if collided:                              # believed moving, sensed still, the ball 0.5 m off
    w.velocity[0, 1] = (0.3, 0.0)
    w.position[0, 0] = w.position[0, 1] + (0.5, 0.0)
    w.velocity[0, 0] = 0.0
  before = w.position[0, 0].copy()
  team.plan(observation)
  return {k: float(v[0]) for k, v in team.send().items()}, w.position[0, 0] - before


def test_a_kick_the_server_did_not_carry_out_is_not_predicted_nor_silences_the_next_cycle():
  # The framework's world model does not predict a kick sense_body did not count
  # (performedCommands), and without a felt collision marks it processed, so its
  # ActHandler sends the next command.
  sent, moved = _kick_out_of_reach(counted=False)
  assert sent["command"] != 0.0
  assert np.hypot(*moved) < 1e-9                          # the still ball stays still
  sent, moved = _kick_out_of_reach(counted=True)
  assert sent["command"] != 0.0                             # an ordinary cycle
  assert np.hypot(*moved) > 0.4                             # the counted kick is predicted


def test_after_a_kick_not_carried_out_a_felt_collision_silences_the_next_cycle():
  # "previous message not processed yet; don't send" (ActHandler::sendCommands): the
  # collision branch of updateAgentAndBallAfterSense leaves the kick queued.
  nothing = {"command": 0.0, "power": 0.0, "direction": 0.0, "neck": 0.0}
  silent, _ = _kick_out_of_reach(counted=False, collided=True)
  assert silent == nothing
  sent, _ = _kick_out_of_reach(counted=True, collided=True)
  assert sent != nothing                  # a counted kick: it sends (here a turn of the neck)


# The framework's silent cycles, from the server's own logs (hand-coded (2005 rule), quantised
# vision, 30 episodes of server/run.py --player-log, build 922b3eef376644bd): of 52 kicks the
# server did not carry out (sense_body's kick count unchanged), 8 were followed by a cycle
# without a command; the framework skips one only where its sense_body update felt a
# collision.
SERVER_SILENT_AFTER_FAILED_KICK = 8 / 52


class FailedKicks(Recorder):
  """Each kick the server did not carry out, and whether the player's next cycle was silent."""

  def __init__(self):
    self.followed_by_silence, self._failed, self._kicks = [], None, None

  def on_cycle(self, runner):
    m, kicks = runner.team.memory[0], runner.step.observation["self_kicks"]
    if self._failed is not None:       # this cycle's command came after a failed kick
      self.followed_by_silence += list(m["hole"][self._failed] == 1)
    sent = m["command"] == KICK
    before = np.zeros_like(kicks) if self._kicks is None else self._kicks
    self._failed = np.flatnonzero(sent & (kicks == before))
    self._kicks = kicks.copy()

  def on_episode_end(self, runner, end):
    self._failed, self._kicks = None, None


def test_a_kick_the_server_did_not_carry_out_silences_the_next_cycle_only_after_a_collision():
  env = tasks.load(seed=4, vision="quantised")
  t = env.task
  team = Team(t.keepers, t.takers, t.config["region"],
              policies.make("hand-2005", t.keepers, t.takers, seed=4))
  failed = FailedKicks()
  Runner(env, team, [failed]).run(200)
  silent = np.asarray(failed.followed_by_silence, float)
  assert len(silent) >= 100
  # Before, every such kick was followed by a silent cycle.
  assert 0.0 < silent.mean() < 2 * SERVER_SILENT_AFTER_FAILED_KICK + 0.1, silent.mean()
