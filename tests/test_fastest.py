"""Who gets to the ball first under fullstate, as the framework's keepers judge it
(`skills.fastest`), against numbers worked out from WorldModelPredict.cc by hand."""

import math
import pickle

import numpy as np

from keepaway_mj import constants
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.game import Game
from keepaway_mj.skills import fastest
from keepaway_mj.skills.motion import ball_after

C = constants.make(20.0)[0]


def test_cycles_for_distance_counts_full_dashes_from_standing():
  # predictNrCyclesForDistance from speed 0: the speed after each full dash is 0.6, 0.84,
  # 0.936, ... (0.6 + 0.4 × the last), so 10 m less the 1.085 m reach take 10 dashes
  # (after 9 the player has covered 8.33 m, 1.67 m short), and 2.6 m take 3 (0.6 + 0.84 +
  # 0.936 = 2.376 m ≥ 2.6 − 1.085).
  assert fastest.cycles_for_distance(10.0, 0.0, C) == 10
  assert fastest.cycles_for_distance(2.6, 0.0, C) == 3
  assert fastest.cycles_for_distance(1.0, 0.0, C) == 0      # already within reach


def test_another_player_is_counted_through_its_turns_then_straight_dashes():
  # Standing and facing 0°: a point 8 m ahead needs 8 dashes (6.33 m covered after 7, with
  # 8 − 1.085 = 6.915 m needed); one 8 m to the left needs a turn first (90° at speed 0 is
  # one turn), then the same dashes: 9.
  assert fastest.cycles_to_point(0.0, 0.0, 0.0, 0.0, 0.0, 8.0, 0.0, False, C) == 8
  assert fastest.cycles_to_point(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 8.0, False, C) == 9


def test_under_fullstate_a_running_teammate_is_judged_standing_and_facing_zero():
  # The ball rests at the centre.  Keeper 2 (object 2) stands 2.6 m away and truly runs at
  # it (0.5 m/cycle, facing it): it would be there first.  But the framework's world model
  # under fullstate holds no "last see" body angle or velocity for it: standing, facing 0°,
  # it needs a 90° turn and 3 dashes (4 cycles).  Keeper 1 (the agent, 2.8 m away, facing
  # the ball) needs 3 dashes (0.6 + 0.84 + 0.936 ≥ 2.8 − 1.085), so it is the fastest,
  # found at k = 3 (the ball's position after 3 cycles, here the same point).
  pos = np.array([[0.0, 0.0], [2.8, 0.0], [0.0, 2.6], [9.0, 9.0], [-9.0, 9.0], [-9.0, -9.0]])
  vel = np.zeros_like(pos)
  vel[2] = [0.0, -0.5]
  conf = np.ones(6)
  assert fastest.cycles_to_point(0.0, 2.6, 0.0, -0.5, -math.pi / 2, 0.0, 0.0, False, C) == 2
  assert fastest.fastest_teammate(1, pos, vel, math.pi, conf, 3, C) == (1, 3)
  # Seen from keeper 2 itself (its own true state), it is the fastest: 2 cycles.
  assert fastest.fastest_teammate(2, pos, vel, -math.pi / 2, conf, 3, C) == (2, 2)


def test_the_pass_origin_is_the_ball_where_the_fastest_will_reach_it():
  # A ball rolling at 1 m/cycle toward a teammate 6 m ahead of it along +x, judged standing
  # and facing 0° (away from the ball: it must turn round).  The origin lies on the ball's
  # path, the ball's position after the count predictNrCyclesToObject gives.
  pos = np.array([[0.0, 0.0], [-5.0, -5.0], [6.0, 0.0], [9.0, 9.0], [-9.0, 9.0], [-9.0, -9.0]])
  vel = np.zeros_like(pos)
  vel[0] = [1.0, 0.0]
  x, y = fastest.pass_origin(2, 1, pos, vel, 0.0, C)
  assert y == 0.0 and 0.0 < x < 6.0
  n = round(math.log(1.0 - x * (1.0 - C["ball_decay"])) / math.log(C["ball_decay"]))
  assert np.allclose((x, y), ball_after(0.0, 0.0, 1.0, 0.0, n, C))
  # The ball at rest: the origin is where it lies.
  vel[0] = 0.0
  assert fastest.pass_origin(2, 1, pos, vel, 0.0, C) == (0.0, 0.0)


def test_full_vision_games_play_the_framework_fullstate_keepers():
  assert Game(vision="full").team(None).fullstate
  assert not Game(vision="quantised").team(None).fullstate
  team = Team(3, 2, 20.0, policies.Hold(3, 2), fullstate=True)
  assert pickle.loads(pickle.dumps(team)).fullstate
