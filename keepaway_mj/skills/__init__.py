"""The skills and the world model: pure functions from one agent's beliefs to one command.

HoldBall, PassBall, GoToBall and GetOpen for the keepers, the takers' chase-and-hold,
and where to look.  All are numba functions over one agent's belief arrays (objects
indexed ball first, then keepers, then takers), so a whole team costs microseconds.
"""

SKILL_NAMES = ("GetOpen", "GoToBall", "HoldBall", "PassBall", "Decide", "StandOff", "FindBall")
GETOPEN, GOTOBALL, HOLD, PASS, DECIDE, STAND_OFF, FIND_BALL = range(len(SKILL_NAMES))
