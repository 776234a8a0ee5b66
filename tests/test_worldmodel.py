"""The world model between sees: beliefs predicted by the server's own rules (noise off),
and the framework's where it guesses (a collision, "opp has it").

The agent starts from exact beliefs, the real task runs one cycle, and the agent gets
no see of the ball: its prediction must then equal the server's state, or the
framework's belief where the framework does not know the state.
"""

import numpy as np
import pytest

from conftest import DASH, KICK, command, idle, place
from keepaway_mj import constants, tasks
from keepaway_mj.skills import communication, worldmodel

C = constants.make(40.0)[0]
FAR = [[-19.0, 19.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]
KICKED = worldmodel.WorldModel(5).kicked.shape     # (players, what own_kick stores)
NOTHING_HEARD = np.zeros((5, communication.SAID))


def field(ball, ball_v, me_v=(0.0, 0.0)):
  env = tasks.load(noise=False, seed=0, region=40.0)
  env.reset()
  positions = np.vstack([ball, [0.0, 0.0], FAR])
  velocities = np.zeros_like(positions)
  velocities[0], velocities[1] = ball_v, me_v
  place(env, positions, velocities, np.zeros(5), np.zeros(5))
  return env


def exact_beliefs(env):
  players = env.task.players
  pos = np.repeat(env.physics.positions()[None], players, 0)
  vel = np.repeat(env.physics.velocities()[None], players, 0)
  return pos, vel, np.ones(pos.shape[:2])


def update_without_ball(env, pos, vel, conf, kicked):
  """One cycle of beliefs in which nobody sees the ball; every agent senses only itself."""
  players = env.task.players
  truth_pos, truth_vel = env.physics.positions(), env.physics.velocities()
  visible = np.zeros((players, players + 1), bool)
  visible[np.arange(players), np.arange(players) + 1] = True
  obs_pos = np.repeat(truth_pos[None], players, 0)
  obs_vel = np.repeat(truth_vel[None], players, 0)
  age = np.where(visible, 0.0, 1.0)
  facing = np.zeros((players, players + 1))
  worldmodel.update(visible, obs_pos, obs_vel, facing.copy(), age, kicked, NOTHING_HEARD,
                    env.task.keepers, False, C, pos, vel, facing, conf, np.zeros(len(conf)))


@pytest.mark.parametrize("ball,ball_v", [((1.2, 0.0), (-1.5, 0.0)),      # a pass into the body
                                         ((0.9, 0.9), (-0.8, -1.0)),
                                         ((-2.0, 0.3), (1.9, -0.1))])
def test_a_ball_that_hits_a_still_agent_between_sees_is_believed_bounced(ball, ball_v):
  """`updateAgentAndBallAfterSense`: the agent, standing, predicts the ball inside it (within
  0.385 m), so it hit; `updateBallForCollision` puts it 0.2 m away along the line from the
  agent, its velocity (after the decay) times −0.1.  The server puts it touching (0.385 m)."""
  env = field(ball, ball_v)
  pos, vel, conf = exact_beliefs(env)
  env.step(idle(env))
  truth_pos, truth_vel = env.physics.positions(), env.physics.velocities()
  assert np.hypot(*(truth_pos[0] - truth_pos[1])) == pytest.approx(C["touch"], abs=1e-9)
  assert np.hypot(*truth_vel[0]) < 0.1 * np.hypot(*ball_v)
  update_without_ball(env, pos, vel, conf, np.zeros(KICKED))
  free = np.add(ball, ball_v)
  np.testing.assert_allclose(pos[0, 0], 0.2 * free / np.hypot(*free), atol=1e-9)
  np.testing.assert_allclose(vel[0, 0], -0.1 * C["ball_decay"] * np.asarray(ball_v), atol=1e-9)
  assert np.hypot(*(pos[0, 0] - truth_pos[0])) < 0.2
  # A far agent does not feel the bounce: its ball flies on.
  np.testing.assert_allclose(pos[2, 0], free, atol=1e-9)


def test_an_agent_that_runs_into_the_ball_feels_it_in_its_own_velocity():
  """Keeper 1 runs at 0.5 m/cycle into a ball coming at it; the server bounces both.  The
  ball's free path ends 0.41 m from where keeper 1 was, not inside it, but sense_body
  reports its velocity turned back and cut below a quarter, so the framework's test
  (`updateAgentAndBallAfterSense`) finds the collision; a keeper whose own velocity says
  nothing (keeper 2, standing) believes the ball rolled on."""
  env = field((1.6, 0.1), (-1.2, 0.0), me_v=(0.5, 0.0))
  pos, vel, conf = exact_beliefs(env)
  env.step(idle(env))
  truth_vel = env.physics.velocities()
  assert truth_vel[1, 0] < 0.0 < 0.5 and np.hypot(*truth_vel[1]) < 0.125
  update_without_ball(env, pos, vel, conf, np.zeros(KICKED))
  free = np.array([0.4, 0.1])
  np.testing.assert_allclose(pos[0, 0], 0.2 * free / np.hypot(*free), atol=1e-9)
  np.testing.assert_allclose(vel[0, 0], (0.12 * C["ball_decay"], 0.0), atol=1e-9)
  np.testing.assert_allclose(pos[1, 0], free, atol=1e-9)


@pytest.mark.parametrize("power,direction", [(1.0, 0.0), (0.6, 0.5), (-0.8, 0.25)])
def test_the_agents_own_kick_is_predicted_between_sees(power, direction):
  env = field((0.6, 0.2), (0.1, -0.05))
  pos, vel, conf = exact_beliefs(env)
  kicked = np.zeros(KICKED)
  row = np.array([KICK, power, direction, 0.0])
  worldmodel.own_kick(1, pos[0], 0.0, row, C, kicked[0])
  env.step(command(env, 0, KICK, power, direction))
  update_without_ball(env, pos, vel, conf, kicked)
  np.testing.assert_allclose(pos[0, 0], env.physics.positions()[0], atol=1e-9)
  np.testing.assert_allclose(vel[0, 0], env.physics.velocities()[0], atol=1e-9)


def see_all(env, pos, vel, conf):
  """One cycle of beliefs in which every agent sees everything exactly."""
  players = env.task.players
  truth_pos, truth_vel = env.physics.positions(), env.physics.velocities()
  visible = np.ones((players, players + 1), bool)
  obs_pos = np.repeat(truth_pos[None], players, 0)
  obs_vel = np.repeat(truth_vel[None], players, 0)
  facing = np.zeros((players, players + 1))
  worldmodel.update(visible, obs_pos, obs_vel, facing.copy(), np.zeros(visible.shape),
                    np.zeros(KICKED), NOTHING_HEARD, env.task.keepers, True, C, pos, vel, facing,
                    conf, np.zeros(len(conf)))


def test_a_seen_ball_an_opponent_can_kick_is_believed_at_rest():
  """The framework's "opp has it": keeper 1 at the origin can kick the moving ball, so the
  takers (agents 3 and 4) believe it still; keeper 1 itself, which can kick it too, and
  keeper 2, whose opponents are far, see its velocity."""
  env = field((0.9, 0.0), (0.0, 0.8))
  pos, vel, conf = exact_beliefs(env)
  see_all(env, pos, vel, conf)
  np.testing.assert_allclose(vel[0, 0], (0.0, 0.8))
  np.testing.assert_allclose(vel[1, 0], (0.0, 0.8))
  for taker in (3, 4):
    np.testing.assert_allclose(pos[taker, 0], (0.9, 0.0))
    np.testing.assert_array_equal(vel[taker, 0], (0.0, 0.0))
  # Out of the keeper's reach (1.085 m) the takers see the velocity again.
  env = field((1.2, 0.0), (0.0, 0.8))
  pos, vel, conf = exact_beliefs(env)
  see_all(env, pos, vel, conf)
  np.testing.assert_allclose(vel[3, 0], (0.0, 0.8))


def test_a_dead_reckoned_ball_that_reaches_an_opponent_is_believed_stopped():
  """Between sees the ball rolls into keeper 1's reach: the takers then believe it stopped
  where it got to; keeper 2 (no taker near) rolls it on with the server's decay."""
  env = field((2.5, 0.0), (-1.5, 0.0))
  pos, vel, conf = exact_beliefs(env)
  env.step(idle(env))
  update_without_ball(env, pos, vel, conf, np.zeros(KICKED))
  for taker in (3, 4):
    np.testing.assert_allclose(pos[taker, 0], (1.0, 0.0), atol=1e-9)
    np.testing.assert_array_equal(vel[taker, 0], (0.0, 0.0))
  np.testing.assert_allclose(vel[2, 0], (-1.5 * C["ball_decay"], 0.0), atol=1e-9)


def see_ball(env, pos, vel, conf, seen_vel, fullstate):
  """One cycle in which every agent sees everything where it is, the ball moving at
  `seen_vel` (m/cycle) as the see reports it."""
  players = env.task.players
  visible = np.ones((players, players + 1), bool)
  obs_pos = np.repeat(env.physics.positions()[None], players, 0)
  obs_vel = np.zeros_like(obs_pos)
  obs_vel[:, 0] = seen_vel
  facing = np.zeros((players, players + 1))
  worldmodel.update(visible, obs_pos, obs_vel, facing.copy(), np.zeros(visible.shape),
                    np.zeros(KICKED), NOTHING_HEARD, env.task.keepers, fullstate, C, pos, vel,
                    facing, conf, np.zeros(len(conf)))
  return vel[1, 0]          # keeper 2's belief: no one near the ball


@pytest.mark.parametrize("seen,fullstate,expected", [
    ((0.97, 0.02), False, (0.955, 0.01)),     # within 2·0.05·0.94 of the prediction: averaged
    ((0.80, 0.00), False, (0.80, 0.00)),      # 0.14 off: a kick or a collision, taken as seen
    ((0.97, 0.02), True, (0.97, 0.02)),       # a fullstate is taken as it comes
    ((3.00, 0.00), False, (2.70, 0.00)),      # over (1 + 0.05)·2.7: the cap
])
def test_a_seen_ball_velocity_is_averaged_with_the_prediction_as_the_framework_does(
    seen, fullstate, expected):
  """`calculateStateBall`: a seen velocity within 2·ball_rand·|v| of the predicted v in both
  components is averaged with it.  The belief was (1, 0), so the prediction is (0.94, 0)."""
  env = field((5.0, 5.0), (0.0, 0.0))
  pos, vel, conf = exact_beliefs(env)
  vel[:, 0] = (1.0, 0.0) if seen[0] < 2.0 else (2.7, 0.0)
  np.testing.assert_allclose(see_ball(env, pos, vel, conf, seen, fullstate), expected,
                             atol=1e-12)


def test_a_late_see_works_the_agents_kick_out_again_from_the_ball_it_shows():
  """`predictBallInfoAfterCommand` after a see that came after the think: keeper 1 kicked a
  ball it believed 0.1 m from where it was; the late see shows the ball where it was before
  the kick, and the kick worked out again from there lands the belief where the server put the
  ball.  Predicted from the belief it kicked with, it would be off."""
  env = field((0.6, 0.2), (0.0, 0.0))
  pos, vel, conf = exact_beliefs(env)
  before = env.physics.positions()[0].copy()
  wrong = pos.copy()
  wrong[0, 0] = before + (0.0, 0.1)
  kicked = np.zeros(KICKED)
  worldmodel.own_kick(1, wrong[0], 0.0, np.array([KICK, 0.8, 0.1, 0.0]), C, kicked[0])
  env.step(command(env, 0, KICK, 0.8, 0.1))
  truth = env.physics.positions()[0]
  players = env.task.players
  visible = np.zeros((players, players + 1), bool)
  visible[np.arange(players), np.arange(players) + 1] = True
  visible[0, 0] = True
  obs_pos = np.repeat(env.physics.positions()[None], players, 0)
  obs_vel = np.repeat(env.physics.velocities()[None], players, 0)
  obs_pos[0, 0], obs_vel[0, 0] = before, (0.0, 0.0)          # last cycle's ball, seen late
  age = np.where(visible, 0.0, 1.0)
  age[0, 0] = 1.0
  facing = np.zeros((players, players + 1))
  worldmodel.update(visible, obs_pos, obs_vel, facing.copy(), age, kicked, NOTHING_HEARD,
                    env.task.keepers, False, C, pos, vel, facing, conf, np.zeros(len(conf)))
  np.testing.assert_allclose(pos[0, 0], truth, atol=1e-9)
  stale = wrong[0, 0] + kicked[0, :2]                        # the kick as first believed
  assert np.hypot(*(stale - truth)) > 0.05


def unseen_cycle(env, pos, vel, conf, kicked, last_seen_at):
  """One cycle of beliefs in which no see comes: each agent's own slot keeps the position its
  last see gave (`last_seen_at`, objects × 2), sense_body its exact velocity."""
  players = env.task.players
  truth_pos, truth_vel = env.physics.positions(), env.physics.velocities()
  visible = np.zeros((players, players + 1), bool)
  obs_pos = np.repeat(np.asarray(last_seen_at)[None], players, 0)
  obs_vel = np.repeat(truth_vel[None], players, 0)
  age = np.ones((players, players + 1))
  facing = np.zeros((players, players + 1))
  worldmodel.update(visible, obs_pos, obs_vel, facing.copy(), age, kicked, NOTHING_HEARD,
                    env.task.keepers, False, C, pos, vel, facing, conf, np.zeros(len(conf)))
  return truth_pos


def full_dash_unseen(env):
  """Agent 0, its beliefs exact, dashes at full power from rest; the next cycle brings no see.
  Returns its beliefs (pos, vel, conf) after that cycle, its own-command record and the true
  positions."""
  pos, vel, conf = exact_beliefs(env)
  start = env.physics.positions().copy()
  kicked = np.zeros(KICKED)
  worldmodel.own_kick(1, pos[0], 0.0, np.array([DASH, 1.0, 0.0, 0.0]), C, kicked[0])
  env.step(command(env, 0, DASH, 1.0))
  return pos, vel, conf, kicked, unseen_cycle(env, pos, vel, conf, kicked, start)


def test_between_sees_the_agent_moves_itself_by_the_velocity_sense_body_reports():
  """`updateAgentAndBallAfterSense` without a collision: last cycle's place plus the reported
  velocity ÷ player_decay, which is the move the server made (a full dash from rest: 0.6 m)."""
  env = field((5.0, 5.0), (0.0, 0.0))
  pos, vel, conf, kicked, truth = full_dash_unseen(env)
  np.testing.assert_allclose(truth[1], (0.6, 0.0), atol=1e-9)
  np.testing.assert_allclose(pos[0, 1], truth[1], atol=1e-9)


def test_a_collision_between_sees_leaves_the_agent_where_its_dash_would_have_put_it():
  """Dashing into a still ball 0.7 m ahead: the server parts them and turns the agent's
  velocity back (× −0.1); the framework feels it in sense_body's velocity and believes itself
  where the dash would have put it, 0.6 m on (`pos` from `predictStateAfterCommand`), though
  the server left it short of that, until its next see places it again."""
  env = field((0.7, 0.0), (0.0, 0.0))
  pos, vel, conf, kicked, truth = full_dash_unseen(env)
  np.testing.assert_allclose(pos[0, 1], (0.6, 0.0), atol=1e-9)
  assert truth[1, 0] < 0.6 - 0.05
  # A see of this cycle (not fullstate) places it where it is.
  players = env.task.players
  visible = np.ones((players, players + 1), bool)
  obs_pos = np.repeat(env.physics.positions()[None], players, 0)
  obs_vel = np.repeat(env.physics.velocities()[None], players, 0)
  facing = np.zeros((players, players + 1))
  worldmodel.update(visible, obs_pos, obs_vel, facing.copy(), np.zeros(visible.shape), kicked,
                    NOTHING_HEARD, env.task.keepers, False, C, pos, vel, facing, conf,
                    np.zeros(len(conf)))
  np.testing.assert_allclose(pos[0, 1], env.physics.positions()[1], atol=1e-12)
