"""The skills and the world model: pure functions from one agent's beliefs to one command.

HoldBall, PassBall, GoToBall and GetOpen for the keepers, the takers' play, and where
to look, after the keepaway framework.  All are numba functions over one agent's
belief arrays (objects indexed ball first, then keepers, then takers).  A command is
a row [command, power, direction, neck] as the task takes it (see
`keepaway_mj.tasks.keepaway.Keepaway`), so a whole team costs microseconds.
"""

SKILL_NAMES = ("GetOpen", "GoToBall", "HoldBall", "PassBall", "Decide", "FaceBall", "FindBall",
               "Mark")
GETOPEN, GOTOBALL, HOLD, PASS, DECIDE, FACE_BALL, FIND_BALL, MARK = range(len(SKILL_NAMES))
