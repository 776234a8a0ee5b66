"""A plain transcription of the keepaway framework's keeper-support decision (degrees, metres).

WorldModelPredict.cc predictNrCyclesToPoint / predictNrCyclesForDistance /
predictCommandToMoveToPos / predictCommandTurnTowards / predictNrCyclesToObject and
WorldModelHighLevel.cc createInterceptFeatures (FEATURE_FASTEST_TEAMMATE_TO_BALL).
`mate_body`/`mate_vel` override what the world model holds as a teammate's body angle and
velocity "last see" (under fullstate never set: the velocity is VecPosition's (0, 0), the
body angle an uninitialised member).
"""
import math

DECAY, BALL_DECAY, INERTIA, DPR, SPEED_MAX = 0.4, 0.94, 5.0, 0.006, 1.0
KICK = 0.7 + 0.3 + 0.085
EPS = 0.0001
WHEN_TO_INTERCEPT = 30


def norm(a):
  while a > 180: a -= 360
  while a < -180: a += 360
  return a


def direction(dx, dy):
  return math.degrees(math.atan2(dy, dx))


def ball_after(b, k):
  x, y, vx, vy = b
  s = math.hypot(vx, vy)
  d = s * (1 - BALL_DECAY ** k) / (1 - BALL_DECAY)
  if s == 0:
    return x, y
  return x + d * vx / s, y + d * vy / s


def angle_for_turn(ang, speed):
  a = ang * (1.0 + INERTIA * speed)
  return max(-180.0, min(180.0, a))


def after_dash(power, pos, vel, body):
  acc = power * DPR
  vx, vy = vel
  if acc > 0:
    vx += acc * math.cos(math.radians(body)); vy += acc * math.sin(math.radians(body))
  else:
    vx += abs(acc) * math.cos(math.radians(body + 180)); vy += abs(acc) * math.sin(math.radians(body + 180))
  s = math.hypot(vx, vy)
  if s > SPEED_MAX:
    vx, vy = vx * SPEED_MAX / s, vy * SPEED_MAX / s
  pos = (pos[0] + vx, pos[1] + vy)
  return pos, (vx * DECAY, vy * DECAY)


def after_turn(angle, pos, vel, body):
  eff = angle / (1.0 + INERTIA * math.hypot(*vel))
  body = norm(body + eff)
  pos, vel = after_dash(0.0, pos, vel, body)
  return pos, vel, body


def line_dist(p, ang, q):
  # distance from q to the infinite line through p at angle ang
  ux, uy = math.cos(math.radians(ang)), math.sin(math.radians(ang))
  return abs((q[0] - p[0]) * uy - (q[1] - p[1]) * ux)


def turn_towards(pos, vel, body, to, cycles, dist_back=2.5):
  """predictCommandTurnTowards (bMoveBack false): ('turn', angle) or None."""
  pos0, vel0, body0 = pos, vel, body
  # posPred: min(cycles, 4) cycles of zero-power dashes from pos, vel
  pp, pv = pos, vel
  for _ in range(min(cycles, 4)):
    pp = (pp[0] + pv[0], pp[1] + pv[1]); pv = (pv[0] * DECAY, pv[1] * DECAY)
  d = line_dist(pp, body, to)
  ang_to = norm(direction(to[0] - pp[0], to[1] - pp[1]) - body)
  far = math.hypot(pos[0] - to[0], pos[1] - to[1])
  ratio = 3.0 if far > 20 else (2.0 if far > 10 else 0.9)
  first = None
  turn = 0
  while (d > ratio * KICK or (math.hypot(pp[0] - to[0], pp[1] - to[1]) > dist_back and abs(ang_to) > 90)) and turn < 5:
    ang = norm(direction(to[0] - pp[0], to[1] - pp[1]) - body)
    a = angle_for_turn(ang, math.hypot(*vel))
    if first is None:
      first = a
    pos, vel, body = after_turn(a, pos, vel, body)
    d = line_dist(pp, body, to)
    ang_to = norm(direction(to[0] - pp[0], to[1] - pp[1]) - body)
    turn += 1
  if turn > 1 and cycles < 4 and math.hypot(pp[0] - to[0], pp[1] - to[1]) < dist_back:
    body, pos, vel = body0, pos0, vel0
    ang = norm(direction(to[0] - pp[0], to[1] - pp[1]) + 180 - body)
    a = angle_for_turn(ang, math.hypot(*vel))
    pos, vel, body = after_turn(a, pos, vel, body)
    if line_dist(pp, body, to) < 0.9 * KICK:
      return a
  return first


def first_speed_from_dist(dist, cycles):
  return dist * (1 - DECAY) / (1 - DECAY ** cycles)


def power_for_dash(rel, body, vel, cycles):
  b = math.radians(body)
  dist = rel[0] * math.cos(b) + rel[1] * math.sin(b)
  acc = min(first_speed_from_dist(dist, max(cycles, 1)), SPEED_MAX)
  acc -= vel[0] * math.cos(b) + vel[1] * math.sin(b)
  return max(-100.0, min(100.0, acc / DPR))


def move_command(pos, vel, body, to, cycles):
  a = turn_towards(pos, vel, body, to, cycles)
  if a is not None:
    return ("turn", a)
  return ("dash", power_for_dash((to[0] - pos[0], to[1] - pos[1]), body, vel, cycles))


def cycles_for_distance(dist, speed):
  prev, n = -1.0, 0
  while dist > KICK and (abs(speed - prev) > EPS or speed < 0.3) and n < 40:
    prev = speed
    speed = min(speed + 100 * DPR, SPEED_MAX)
    dist = max(0.0, dist - speed)
    speed *= DECAY
    n += 1
  speed /= DECAY
  if dist > KICK:
    n += int(math.ceil((dist - KICK) / speed))
  return max(0, n)


def cycles_to_point(pos, vel, body, to, me):
  """predictNrCyclesToPoint; `me`: the agent itself (its own loop to the end)."""
  if math.hypot(to[0] - pos[0], to[1] - pos[1]) < KICK:
    return 0
  des = direction(to[0] - pos[0], to[1] - pos[1])
  n = 0
  kind, val = move_command(pos, vel, body, to, 1)
  ang = norm(body - des)
  while kind == "turn" or (abs(ang) > 20 and kind == "dash" and val < 0):
    n += 1
    if kind == "turn":
      pos, vel, body = after_turn(val, pos, vel, body)
    else:
      pos, vel = after_dash(val, pos, vel, body)
    if math.hypot(to[0] - pos[0], to[1] - pos[1]) < KICK:
      return n
    kind, val = move_command(pos, vel, body, to, 1)
    ang = norm(body - des)
  if not me:
    b = math.radians(body)
    v = vel[0] * math.cos(b) + vel[1] * math.sin(b)
    return n + cycles_for_distance(math.hypot(to[0] - pos[0], to[1] - pos[1]), v)
  while math.hypot(to[0] - pos[0], to[1] - pos[1]) > KICK and n < 200:
    kind, val = move_command(pos, vel, body, to, 1)
    if kind == "turn":
      pos, vel, body = after_turn(val, pos, vel, body)
    else:
      pos, vel = after_dash(val, pos, vel, body)
    n += 1
  return n


def fastest_teammate(ball, keepers, me, mate_state):
  """FEATURE_FASTEST_TEAMMATE_TO_BALL from createInterceptFeatures, as far as the keepers go.

  keepers: list of (pos, vel, body) true states; mate_state(j) -> (pos, vel, body) the world
  model uses for teammate j != me.  Returns (object index, cycles).  Opponents only end the
  search (bFinishedOpponents), and a teammate search after that uses getFastestInSetTo(pos);
  this ignores that case (the loop ends with teammates found within the 30-cycle horizon).
  """
  states = [keepers[j] if j == me else mate_state(j) for j in range(len(keepers))]
  k = -1
  while k <= WHEN_TO_INTERCEPT:
    k += 1
    p = ball_after(ball, k)
    best, who = 100, None
    for j, (pos, vel, body) in enumerate(states):
      if math.hypot(pos[0] - p[0], pos[1] - p[1]) / SPEED_MAX < k + 1:
        c = cycles_to_point(pos, vel, body, p, j == me)
        if c < best:
          best, who = c, j
    if best <= k or k == WHEN_TO_INTERCEPT:
      return who, (k if k < WHEN_TO_INTERCEPT else 100)
  return None, 100


def cycles_to_object(ball, state, is_me):
  """predictNrCyclesToObject(fastest, BALL) for a teammate (not the agent)."""
  pos = state[0]
  if math.hypot(pos[0] - ball[0], pos[1] - ball[1]) > 40:
    return 101
  if math.hypot(ball[2], ball[3]) < 0.01:
    return cycles_to_point(*state, (ball[0], ball[1]), is_me)
  n, to_obj = 0, 100
  prev = (-1000.0, -1000.0)
  obj = (0.0, 0.0)
  while n <= to_obj and n < WHEN_TO_INTERCEPT and math.hypot(obj[0] - prev[0], obj[1] - prev[1]) > EPS:
    n += 1
    prev = obj
    obj = ball_after(ball, n)
    if math.hypot(pos[0] - obj[0], pos[1] - obj[1]) / SPEED_MAX < n + 1:
      to_obj = cycles_to_point(*state, obj, is_me)
  return to_obj


def fastest_to_point(states, members, p, me):
  """getFastestInSetTo(set, pos, (0,0), 0): (object, cycles)."""
  best, who = 100, None
  for j in members:
    pos = states[j][0]
    if math.hypot(pos[0] - p[0], pos[1] - p[1]) / SPEED_MAX < best:
      c = cycles_to_point(*states[j], p, j == me)
      if c < best:
        best, who = c, j
  return who, best


def fastest_teammate_features(ball, states, me, keepers=3):
  """FEATURE_FASTEST_TEAMMATE_TO_BALL as createInterceptFeatures logs it: (object, cycles).

  states: (pos, vel, body) per object index (0..keepers-1 teammates, then opponents) as the
  agent's world model holds them; the agent's own is its true state.
  """
  n = len(states)
  for k in range(0, WHEN_TO_INTERCEPT + 1):
    p = ball_after(ball, k)
    min_team, min_opp, obj_team = 100, 100, None
    for j in range(n):
      pos = states[j][0]
      if math.hypot(pos[0] - p[0], pos[1] - p[1]) / SPEED_MAX < k + 1:
        c = cycles_to_point(*states[j], p, j == me)
        if j >= keepers:
          min_opp = min(min_opp, c)
        elif c < min_team:
          min_team, obj_team = c, j
    if min_team <= k:
      return obj_team, k
    if min_opp <= k:
      return fastest_to_point(states, range(keepers), p, me)
    if k == WHEN_TO_INTERCEPT:
      return obj_team, 100
  return None, 100


def in_field(p):
  return abs(p[0]) < 52.5 and abs(p[1]) < 34.0


def predict_coast(pos, vel, n):
  for _ in range(n):
    pos = (pos[0] + vel[0], pos[1] + vel[1]); vel = (vel[0] * DECAY, vel[1] * DECAY)
  return pos


def intercept_ball(ball, state, old=None):
  """predictCommandToInterceptBall for the agent (socClose illegal): (command, cycles, point)."""
  pos0, vel0, body0 = state
  i_min = first = 100
  best_x = None
  d_min_old, d_int = 100.0, 10.0
  i_old = None
  k = 0
  prev = (0.0, 0.0)
  pb = (0.0, 0.0)
  while k <= WHEN_TO_INTERCEPT and k <= first + 20 and in_field(pb):
    pos, vel, body = pos0, vel0, body0
    tmp = ball_after(ball, k)
    vball = (ball[2], ball[3]) if k == 0 else (tmp[0] - pb[0], tmp[1] - pb[1])
    pb = tmp
    pp = predict_coast(pos0, vel0, min(k, 4))
    if math.hypot(pp[0] - pb[0], pp[1] - pb[1]) / SPEED_MAX > k + KICK or not in_field(pb):
      k += 1
      continue
    for i in range(k):
      kind, val = move_command(pos, vel, body, pb, k - i)
      if kind == 'turn':
        pos, vel, body = after_turn(val, pos, vel, body)
      else:
        pos, vel = after_dash(val, pos, vel, body)
    d = math.hypot(pos[0] - pb[0], pos[1] - pb[1])
    if d < KICK:
      if i_min == 100:
        first = i_min = k
      if old is not None and math.hypot(pb[0] - old[0], pb[1] - old[1]) < min(1.0, d_min_old) and d < 0.7 * KICK and math.hypot(*vball) > 0.6:
        i_old, d_int, d_min_old = k, d, math.hypot(pb[0] - old[0], pb[1] - old[1])
      elif d < d_int and d_int > 0.5 * KICK and (k <= i_min + 3 or (i_old is not None and k <= i_old + 3)) and abs(pb[1]) < 32 and abs(pb[0]) < 50:
        i_min, d_int = k, d
        if i_old is not None and i_old == i_min - 1:
          i_old = i_min
    k += 1
  if i_old is not None and not (i_min > i_old + 2):
    i_min = i_old
  else:
    i_min = first
  pb = ball_after(ball, i_min)
  pp = predict_coast(pos0, vel0, min(i_min, 4))
  if math.hypot(pp[0] - pb[0], pp[1] - pb[1]) < 0.5:
    return None, i_min, pb
  return move_command(pos0, vel0, body0, pb, i_min), i_min, pb
