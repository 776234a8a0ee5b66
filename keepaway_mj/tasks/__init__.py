"""The dm_control keepaway task, at the server's cycle: `tasks.load(name, **overrides)`.

## Description

K keepers keep the ball from T takers in a square region, every player sending the soccer
server's commands each 100 ms cycle: the server's motion, collisions, vision and keepaway
referee. `load` returns a `dm_env.Environment`; the skills, policies and learners of the rest
of the package play through it.

```python
import numpy as np
from keepaway_mj import tasks

env = tasks.load("keepaway_3v2", vision="limited", seed=0, time_limit=30)
rng = np.random.default_rng(0)
players = env.task.players
step = env.reset()
while not step.last():
    action = {"command": rng.integers(0, 4, players),   # 0 none, 1 dash, 2 turn, 3 kick
              "power": rng.uniform(-1, 1, players),     # x100
              "direction": rng.uniform(-1, 1, players), # x180 degrees
              "neck": rng.uniform(-1, 1, players)}      # turn_neck, x180 degrees
    step = env.step(action)
print(env.task.end_reason, env.task.cycle / 10, "s")   # "taken", "out" or "time"
```

## Tasks

| name | game |
|---|---|
| `keepaway_3v2` | 3 keepers, 2 takers, 20 m, full vision |
| `keepaway_3v2_limited` | the same in the server's 90° cone |
| `keepaway_3v2_quantised` | the same in the framework's 360° quantised vision |
| `keepaway_4v3` | 4 vs 3 on 25 m |
| `keepaway_5v4` | 5 vs 4 on 30 m |

## Action space

A dict of `(players,)` arrays, keepers first, then takers (`env.action_spec()` gives the
dm_env specs; `tasks.no_op(players)` builds an idle action). One body command a cycle, as in
the server:

| key | values | meaning |
|---|---|---|
| `command` | int 0–3 | 0 none, 1 dash, 2 turn, 3 kick |
| `power` | [−1, 1] | dash or kick power ×100; a dash acts only along the body, a negative dash runs backward, a negative kick kicks opposite to `direction` |
| `direction` | [−1, 1] | ×180°: the turn moment, or the kick direction relative to the body |
| `neck` | [−1, 1] | ×180°: the turn_neck moment, sent with any body command; the neck stays within ±90° of the body |

A turn acts as (1 + u)·moment/(1 + 5·|v|), u uniform in ±0.1 with noise on: a player running
flat out turns about 60° a cycle. A kick with the ball farther than 1.085 m does nothing. An
unknown or missing key, a wrong shape, NaN or inf, a value out of range, or an unknown
command raises `ValueError` naming the player and the field, and changes nothing.

## Observation space

A dict of fixed-shape arrays, one row per player (keepers, then takers); objects are the
ball, then every player.

| key | shape | meaning |
|---|---|---|
| `position`, `velocity` | players × objects × 2 | the last perception of each object (m, m/cycle) |
| `heading` | players × objects | its last perceived body direction (rad; 0 for the ball) |
| `visible` | players × objects | seen this cycle (its own slot: a see came this cycle) |
| `age` | players × objects | cycles since last seen (`inf` before the first sighting) |
| `self_position`, `self_velocity`, `self_heading`, `self_neck` | per player | the player's own state (sense_body, every cycle) |
| `self_kicks` | per player | its kicks the server carried out this episode (sense_body's count: a kick of a ball out of reach does not count) |

- `vision="full"`: 360°, noise-free, every cycle (the paper's Section 6 setting).
- `vision="limited"`: the server's 90° cone around body + neck, everything within 3 m,
  distances quantised as the server does, directions rounded to 1°, velocities as the
  server's see reports them (quantised changes of distance and direction relative to the
  seer), a see every 150 ms (the paper's Section 5 setting).
- `vision="quantised"`: the framework's own setting, the same sees but 360°.
- With either, a keeper's see that the server sends after the think of its cycle reports that
  cycle's state one cycle later (`age` 1), as the framework's keepers got half their sees in
  our harness; the takers' all come in their own cycle.

The true state: `env.physics.positions()` (ball, then players), `velocities()` (after the
decay, as sense_body reports it), `headings()` and `necks()`.

## Rewards

One per player: −1 for keepers and +1 for takers on the step that ends an episode by
`"taken"` or `"out"`, 0 otherwise.

## Episode end

LAST with discount 0 when the ball is taken or goes out; LAST with discount 1 at the time
limit. `env.task.end_reason` says which. The referee is the server's: a count rises each
cycle a taker is within 1.085 m of the ball and resets when only keepers are; the episode
ends in the cycle after it reaches 4. The coach then puts the keepers in the corners, the
takers 0–3 m in from (−,+) and the ball at rest 4 m in from (−,−).

## Arguments

`load(name, **overrides)`: `keepers` (2–11), `takers` (1–11), `region` (side in m, 8–200),
`vision` (`"full"`, `"limited"` or `"quantised"`), `noise` (bool), `seed` (int or None),
`time_limit` (seconds, default unlimited as in the paper). Anything else, or a value out of
range, raises `ValueError` naming it.

## Version history

- keepaway-mj 0.1.0: one body command a cycle, the server's motion and collisions (the
  first versions let players dash in any direction and dash, turn and kick at once).
- 0.2.0: unchanged.
- 0.3.0: the server's movement noise (a polar draw, half the old variance), its collision split
  (EPS and widening), its see's quantised velocity report, the framework's averaging of a seen
  ball velocity and the framework's skills where a replay of the real server's game showed ours
  differed (PassBall's pass speed and full-power kicks, the second taker's turn, dashes toward a
  point, the takers' HoldBall, the interception's tolerance, and, with full vision, who is
  fastest to the ball): the same spaces, longer episodes (see CHANGELOG.md, 0.3.0).
- 0.4.0: unchanged (its one change, the keepers' pass follow-through, is the policy space's,
  a layer above the task).
- 0.5.0: the server's see timing, with quantised or limited vision: a keeper's see sent after
  the think of its cycle reports that cycle's state a cycle later (half the keepers' sees; the
  takers' none), as the framework's players got them in our harness; and the observation
  gains `self_kicks`, sense_body's count of the kicks the server carried out (see
  CHANGELOG.md, 0.5.0).
- 0.6.0: with quantised or limited vision, each player's own slot of `position` (and its
  `visible`, `age`) is where its last see placed it, not where it is now: the server's
  players localise themselves from each see's flags (`self_position` stays exact).
- 0.7.0: with quantised or limited vision, the episode's first observation is the reset's
  see clocks': only a player whose see falls on the reset's boundary sees the new field, one
  whose see of the old episode's last cycle came after its think sees the old field (a cycle
  before the end), the others nothing (see CHANGELOG.md, 0.7.0).
- 0.8.0: with quantised or limited vision, each team's players share one see clock, the
  takers' 50 ms after the keepers': the keepers see in the same cycles as each other, and
  the takers too (see CHANGELOG.md, 0.8.0).
"""

from keepaway_mj.tasks.keepaway import DEFAULTS, TASKS, Environment, Keepaway, load, no_op

__all__ = ["DEFAULTS", "TASKS", "Environment", "Keepaway", "load", "no_op"]
