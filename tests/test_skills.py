"""Skills in constructed situations, played through the real task (noise off unless noted).

Each skill is asked for a command from the true state, the command goes through
`env.step`, and the outcome is checked against the server's rules: what the skill
claims its command does is what the physics then does.
"""

import math

import numpy as np
import pytest

from conftest import DASH, KICK, TURN, command, idle, place
from keepaway_mj import constants, params, tasks
from keepaway_mj.skills.getopen import congestion, get_open, get_open_command, pass_blocked
from keepaway_mj.skills.holdball import hold_ball
from keepaway_mj.skills.kicking import freeze_ball, kick_to_spot
from keepaway_mj.skills.look import neck_toward
from keepaway_mj.skills.motion import ball_after
from keepaway_mj.skills.passball import pass_ball, pass_speed

C = constants.make(20.0)[0]
KICKABLE = params.KICKABLE_RADIUS


def fresh_chase():
  """A player's interception memory with no point remembered (`intercept_ball`)."""
  return np.array([math.nan, math.nan, math.inf])
FAR = [[-19.0, 19.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]   # bystanders, region 40


def field(ball, me, ball_v=(0.0, 0.0), me_v=(0.0, 0.0), heading=0.0, noise=False, seed=0,
          others=FAR):
  """A 40 m task (room to run) with keeper 0 and the ball placed; everyone else far away."""
  env = tasks.load(noise=noise, seed=seed, region=40.0)
  env.reset()
  positions = np.vstack([ball, me, others])
  velocities = np.zeros_like(positions)
  velocities[0], velocities[1] = ball_v, me_v
  place(env, positions, velocities, np.r_[heading, np.zeros(4)], np.zeros(5))
  return env


def beliefs(ball, me, ball_v=(0.0, 0.0), me_v=(0.0, 0.0), others=FAR):
  """`field`'s situation as exact belief arrays (pos, vel): the ball, keeper 0 (object `ME`),
  everyone else."""
  pos = np.vstack([ball, me, others]).astype(float)
  vel = np.zeros_like(pos)
  vel[0], vel[1] = ball_v, me_v
  return pos, vel


ME = 1            # keeper 0's object index


def true_state(env):
  return env.physics.positions().copy(), env.physics.velocities().copy(), env.physics.headings()


def send(env, player, row):
  """Steps the env with `row` = [command, power, direction, neck] for `player`, others idle."""
  step = env.step(command(env, player, int(row[0]), row[1], row[2], row[3]))
  assert not step.last(), "the constructed situation ended the episode"
  return step


def test_ball_prediction_matches_the_simulated_ball():
  env = field([-5.0, 2.0], [0.0, -9.0], ball_v=[1.8, -0.6])
  for t in range(1, 8):
    env.step(idle(env))
    np.testing.assert_allclose(env.physics.positions()[0], ball_after(-5.0, 2.0, 1.8, -0.6, t, C),
                               atol=1e-9)


@pytest.mark.parametrize("ball,target", [((0.6, 0.3), (2.0, -1.0)), ((0.2, -0.9), (-0.9, 0.2)),
                                         ((-0.8, 0.1), (0.0, 0.9))])
def test_a_kick_to_a_spot_lands_there_next_cycle(ball, target):
  env = field(ball, [0.0, 0.0], heading=0.4)
  out = np.zeros(4)
  pos, vel = beliefs(ball, [0.0, 0.0])
  need = kick_to_spot(ME, pos, vel, 0.4, target[0], target[1], C, out)
  assert 0.0 < need <= 1.0 and out[0] == KICK
  send(env, 0, out)
  np.testing.assert_allclose(env.physics.positions()[0], target, atol=1e-9)


@pytest.mark.parametrize("distance", [6.0, 10.0, 15.0, -10.0])
def test_a_pass_leaves_at_pass_speed_and_arrives_at_1_2_m_per_cycle(distance):
  # The framework's getKickSpeedToTravel: n = ln(D·(1/0.94 − 1)/1.2 + 1) / ln(1/0.94) cycles
  # of the series from 1.2 up by 1/0.94, rounded, and v0 = 1.2 / 0.94^n.  A ball at stored
  # speed v has covered (v0 − v)/(1 − 0.94) m, so it is near 1.2 m/cycle when it has covered
  # D.  -10: a pass straight back through the body.
  arrival, loss = C["pass_arrival_speed"], 1.0 - C["ball_decay"]
  env = field([0.7, 0.0], [0.0, 0.0])
  out = np.zeros(4)
  pos, vel = beliefs([0.7, 0.0], [0.0, 0.0], others=[[distance, 0.0]])
  assert pass_ball(ME, pos, vel, 0.0, 2, False, C, out)
  v0 = pass_speed(abs(distance - 0.7), C)
  ratio = 1 / C["ball_decay"]
  n = round(math.log(abs(distance - 0.7) * (ratio - 1) / arrival + 1) / math.log(ratio))
  assert v0 == pytest.approx(arrival * ratio ** n, rel=1e-12)
  send(env, 0, out)
  start = np.array([0.7, 0.0])
  covered, speed = [], []
  for _ in range(12):                     # the ball passes the teammate before it leaves
    pos, vel, _ = true_state(env)
    assert pos[0, 1] == pytest.approx(0.0, abs=1e-9)          # straight at the teammate
    covered.append(np.hypot(*(pos[0] - start)))
    speed.append(np.hypot(*vel[0]))
    send(env, 0, np.zeros(4))
  covered, speed = np.array(covered), np.array(speed)
  assert covered[0] == pytest.approx(v0, abs=1e-9)             # one kick sent it at v0
  np.testing.assert_allclose(speed, v0 - loss * covered, atol=1e-9)
  arrived = np.argmax(covered >= abs(distance - 0.7))
  assert covered[arrived] >= abs(distance - 0.7)
  assert abs(speed[arrived] - arrival) < 0.15


def test_a_pass_from_a_weak_spot_first_brings_the_ball_in_front_then_arrives():
  # The ball 1 m behind the body: a kick there has f ≈ 0.53, too weak for a 15 m pass
  # (it would need more than 105% of full power), so the first kick only repositions it.
  env = field([-1.0, 0.0], [0.0, 0.0])
  target = np.array([15.0, 0.0])
  out = np.zeros(4)
  sent, kicks = [], 0
  for _ in range(6):
    pos, vel, head = true_state(env)
    if np.hypot(*(pos[0] - pos[1])) > KICKABLE:
      break
    with_target = np.vstack([pos, target])          # the pass goes to object 6, the target
    sent.append(pass_ball(ME, with_target, np.vstack([vel, [0.0, 0.0]]), head[0], 6, False, C,
                          out))
    kicks += out[0] == KICK
    send(env, 0, out)
  assert sent[0] is False and sent[-1] is True and kicks >= 2
  speeds, closest = [], math.inf
  for _ in range(40):
    pos, vel, _ = true_state(env)
    d = np.hypot(*(pos[0] - target))
    if d < closest:
      closest, at = d, np.hypot(*vel[0])
    env.step(idle(env))
  assert closest < 1.0 and at == pytest.approx(C["pass_arrival_speed"], abs=0.1)


def test_holdball_keeps_the_ball_kickable_with_no_opponent_near():
  # The ball behind the body, no opponent within 5 m: it goes to the spot 0.875 m straight
  # ahead.  Then the framework's "already there" test (the ball within 0.3 m of the point
  # 0.7 m from the body, here ahead) holds, and the player only turns, toward the opponent
  # goal at (52.5, 0), which keeps the ball where it lies.
  env = field([-0.5, 0.3], [0.0, 0.0], noise=True, seed=3)
  out, commands = np.zeros(4), []
  for _ in range(100):
    pos, vel, head = true_state(env)
    assert np.hypot(*(pos[0] - pos[1])) <= KICKABLE
    hold_ball(ME, pos, vel, head[0], 5, math.nan, C["hold_distance"], C["hold_ratio"],
              C["pitch_half_length"], C, out)
    commands.append(out[0])
    send(env, 0, out)
  pos = env.physics.positions()
  h = env.physics.headings()[0]
  point = pos[1] + C["hold_ratio"] * np.array([math.cos(h), math.sin(h)])
  assert np.hypot(*(pos[0] - point)) <= C["hold_turn_distance"]
  assert commands[0] == KICK and commands.count(KICK) <= 5 and set(commands) <= {KICK, TURN}
  goal = math.atan2(-pos[1, 1], C["pitch_half_length"] - pos[1, 0])
  assert abs(h - goal) < math.radians(2.0)


def test_holdball_moves_a_resting_ball_that_one_kick_cannot_place():
  # The ball 1 m behind the body: a kick there has f ≈ 0.53 (1.43 m/cycle), short of the
  # 1.875 m to the spot ahead.  kickBallCloseToBody kicks at full power toward the spot
  # (stopping a resting ball would be a zero kick, forever) and finishes next cycle.
  env = field([-1.0, 0.0], [0.0, 0.0])
  out = np.zeros(4)
  for t in range(3):
    pos, vel, head = true_state(env)
    assert np.hypot(*(pos[0] - pos[1])) <= KICKABLE
    hold_ball(ME, pos, vel, head[0], 5, math.nan, C["hold_distance"], C["hold_ratio"],
              C["pitch_half_length"], C, out)
    if t == 0:
      assert out[0] == KICK and out[1] == 1.0
    send(env, 0, out)
  pos = env.physics.positions()
  assert np.hypot(*(pos[0] - [C["hold_distance"], 0.0])) <= C["hold_turn_distance"]


def test_a_freeze_that_would_leave_the_ball_behind_kicks_it_toward_the_body():
  # The player coasts away at 0.4 m/cycle: a ball stopped where it is would lie 1.2 m from
  # the body next cycle, out of reach.  freezeBall instead kicks it to 0.7 × 1.085 m from
  # where the body will be.
  env = field([0.8, 0.0], [0.0, 0.0], ball_v=[0.3, 0.0], me_v=[-0.4, 0.0])
  out = np.zeros(4)
  pos, vel = beliefs([0.8, 0.0], [0.0, 0.0], ball_v=[0.3, 0.0], me_v=[-0.4, 0.0])
  freeze_ball(ME, pos, vel, 0.0, C, out)
  assert out[0] == KICK
  send(env, 0, out)
  pos = env.physics.positions()
  np.testing.assert_allclose(pos[1], [-0.4, 0.0], atol=1e-9)
  np.testing.assert_allclose(pos[0], [-0.4 + 0.7 * KICKABLE, 0.0], atol=1e-9)


def test_holdball_puts_the_ball_on_the_far_side_of_the_opponent_in_one_kick():
  others = [[3.0, 0.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]   # keeper 1 plays the opponent
  env = field([0.6, 0.3], [0.0, 0.0], others=others)
  out = np.zeros(4)
  pos, vel = beliefs([0.6, 0.3], [0.0, 0.0], others=others)
  hold_ball(ME, pos, vel, 0.0, 2, math.nan, C["hold_distance"], C["hold_ratio"],
            C["pitch_half_length"], C, out)
  assert out[0] == KICK
  send(env, 0, out)
  np.testing.assert_allclose(env.physics.positions()[0], [-C["hold_distance"], 0.0], atol=1e-9)
  # On the spot but still rolling: a second kick stops it there; then, with the ball
  # resting on the spot, the body turns away from the opponent.
  commands = []
  for _ in range(2):
    pos, vel, head = true_state(env)
    hold_ball(ME, pos, vel, head[0], 2, math.nan, C["hold_distance"], C["hold_ratio"],
              C["pitch_half_length"], C, out)
    commands.append(out[0])
    send(env, 0, out)
    np.testing.assert_allclose(env.physics.positions()[0], [-C["hold_distance"], 0.0],
                               atol=1e-9)
  # The framework's test: the ball rests within 0.3 m of the point 0.7 m from the body in
  # the spot's body-relative angle (180°), so the player turns, toward the opponent goal
  # (52.5, 0), which it already faces: a turn of 0°.
  assert commands == [KICK, TURN]
  assert env.physics.headings()[0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("opp_heading,side", [(math.pi / 2, 1), (-math.pi / 2, -1),
                                              (math.pi, 1), (-3.0, -1),
                                              (0.0, -1), (1e-12, -1), (-1e-12, -1)])
def test_holdball_turns_the_spot_45_degrees_to_the_side_the_opponent_does_not_face(
    opp_heading, side):
  """The framework's holdBall: with the opponent at (3, 0) the spot lies straight away, at
  180°, turned +45° when the opponent's body is turned clockwise of (or along) the line from
  it to the player, else −45°: facing north (+90°) the ball goes south-west.  Facing straight
  away (0°, or within rounding of it) is +180° in the framework's (−180°, 180°]: −45°."""
  others = [[3.0, 0.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]   # keeper 1 plays the opponent
  env = field([0.6, 0.3], [0.0, 0.0], others=others)
  out = np.zeros(4)
  pos, vel = beliefs([0.6, 0.3], [0.0, 0.0], others=others)
  hold_ball(ME, pos, vel, 0.0, 2, opp_heading, C["hold_distance"], C["hold_ratio"],
            C["pitch_half_length"], C, out)
  assert out[0] == KICK
  send(env, 0, out)
  angle = math.pi + side * math.pi / 4
  np.testing.assert_allclose(env.physics.positions()[0],
                             C["hold_distance"] * np.array([math.cos(angle), math.sin(angle)]),
                             atol=1e-9)


@pytest.mark.parametrize("turn,target", [(60.0, 150.0), (60.0, -170.0), (-30.0, -100.0),
                                         (0.0, 45.0), (120.0, 100.0)])
def test_neck_toward_points_body_plus_neck_at_the_target_within_90_degrees(turn, target):
  env = field([-15.0, -15.0], [0.0, 0.0])
  place(env, necks=[math.radians(-40.0), 0.0, 0.0, 0.0, 0.0])
  out = np.array([TURN, 0.0, turn / 180.0, 0.0])
  neck_toward(0.0, math.radians(-40.0), 0.0, math.radians(target), C, out)
  send(env, 0, out)
  body, neck = env.physics.headings()[0], env.physics.necks()[0]
  assert body == pytest.approx(math.radians(turn), abs=1e-9)
  assert abs(neck) <= math.pi / 2 + 1e-12
  off = math.degrees(math.remainder(math.radians(target - turn), 2 * math.pi))
  if abs(off) <= 90.0:
    assert math.remainder(body + neck - math.radians(target), 2 * math.pi) == pytest.approx(
        0.0, abs=1e-9)
  else:
    assert math.degrees(neck) == pytest.approx(math.copysign(90.0, off), abs=1e-9)


def test_getopen_never_picks_a_blocked_point_while_an_open_one_exists():
  rng = np.random.default_rng(4)
  half, n = C["getopen_half_span"], C["getopen_grid"]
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


def test_getopen_runs_to_its_point_then_faces_the_ball():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  # Keeper 1 (object 2) starts 4 m from its point, the ball with keeper 0 at (-6, -6).
  pos = np.array([[-5.5, -6.0], [-6.0, -6.0], [0.0, 0.0], [9.0, 9.0], [-9.0, 9.0], [9.0, -9.0]])
  place(env, pos, np.zeros((6, 2)), [0.0, math.pi, 0.0, 0.0, 0.0], np.zeros(5))
  point = get_open(2, pos, -5.5, -6.0, 4, C)
  out, commands = np.zeros(4), []
  for _ in range(25):
    p, v, h = true_state(env)
    get_open_command(2, p, v, h[1], -5.5, -6.0, 4, C, out)
    commands.append(out[0])
    send(env, 1, out)
  p, h = env.physics.positions(), env.physics.headings()
  assert np.hypot(*(p[2] - point)) <= C["getopen_face_range"]
  # There it turns to the ball every cycle (turnBodyToPoint), however small the angle.
  assert DASH in commands and commands[-3:] == [TURN] * 3
  face = math.atan2(p[0, 1] - p[2, 1], p[0, 0] - p[2, 0])
  assert abs(math.remainder(h[1] - face, 2 * math.pi)) <= 1e-6


def test_accelerate_to_velocity_out_of_reach_sends_the_ball_along_the_aim():
  # accelerateBallToVelocity: the change (2.5, 0) − (0, 0.8) is beyond one kick, so the kick
  # is at full power in the direction aim − asin(0.8 / gain), which cancels the ball's
  # sideways 0.8 m/cycle: the ball leaves along +x at sqrt(gain² − 0.8²) (then decays).
  # (A full kick along the change, as before, leaves it moving sideways too.)
  from keepaway_mj.skills.kicking import accelerate_to_velocity, kick_gain
  pos, vel = beliefs([0.5, 0.0], [0.0, 0.0], ball_v=[0.0, 0.8])
  gain = kick_gain(ME, pos, 0.0, C)
  out = np.zeros(4)
  accelerate_to_velocity(ME, pos, vel, 0.0, 2.5, 0.0, C, out)
  assert out[0] == KICK and out[1] == 1.0
  assert math.isclose(out[2] * math.pi, -math.asin(0.8 / gain), abs_tol=1e-12)
  env = field([0.5, 0.0], [0.0, 0.0], ball_v=[0.0, 0.8])
  send(env, 0, out)
  v = env.physics.velocities()[0]
  assert abs(v[1]) < 1e-9
  assert math.isclose(v[0], math.sqrt(gain * gain - 0.64) * params.BALL.decay, rel_tol=1e-9)
  # Within reach, it is the exact kick.
  accelerate_to_velocity(ME, pos, vel, 0.0, 1.0, 0.0, C, out)
  env = field([0.5, 0.0], [0.0, 0.0], ball_v=[0.0, 0.8])
  send(env, 0, out)
  np.testing.assert_allclose(env.physics.velocities()[0], [params.BALL.decay, 0.0], atol=1e-9)
