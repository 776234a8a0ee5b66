"""The movement noise the server's game log shows: is it polar (v12 on) or per component (v9)?

  python scripts/noise_residuals.py GAME.rcg KA.kwy --episodes 300

For the ball in cycles where nobody kicked, and for players who sent no body command
(coasting) or a turn, with nothing within touching range after the move: the residual
pos(t+1) − pos(t) − vel(t) is the noise alone (no acceleration; the stored velocity is
the next move).  Divided by r·|vel(t)| it is uniform in the unit disc if the noise is
polar (radius U(0, 1), angle U(−π, π)): |n| ≤ 1, mean |n| = 1/2; and uniform in the
square [−1, 1]² if per component: |n| up to √2, mean |n| ≈ 0.765.  Issue 22, part 5.
"""

import argparse
import sys

import numpy as np

from keepaway_mj import params
from keepaway_mj.experiments import server_replay


def residuals(data, who, rand, min_speed):
  """Normalised noise samples (N, 2) for object `who` (0 ball, 1.. players)."""
  out = []
  ep, cyc = data["episode"], data["cycle"]
  for i in range(len(cyc) - 2):
    if ep[i + 2] != ep[i] or cyc[i + 1] != cyc[i] + 1:
      continue                                   # the next show may be the coach's reset
    ball, players, counts = data["ball"], data["players"], data["counts"]
    sent = counts[i + 1] - counts[i]
    if who == 0:
      if sent[:, 0].any():
        continue
      p0, v0, p1 = ball[i, :2], ball[i, 2:], ball[i + 1, :2]
    else:
      k = who - 1
      if sent[k, 1] or sent[k, 0]:               # a dash accelerates; a kick may not count
        continue
      p0, v0, p1 = players[i, k, :2], players[i, k, 2:4], players[i + 1, k, :2]
    speed = np.hypot(*v0)
    if speed < min_speed:
      continue
    others = np.vstack([ball[i + 1, None, :2], players[i + 1, :, :2]])
    gaps = np.hypot(*(others - p1).T)
    gaps = np.delete(gaps, who)
    if gaps.min() < 0.8:                          # a collision may have moved it
      continue
    out.append((p1 - p0 - v0) / (rand * speed))
  return np.array(out)


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("rcg")
  p.add_argument("kwy")
  p.add_argument("--episodes", type=int, default=300)
  a = p.parse_args(argv)
  data = server_replay.read_game_log(a.rcg, a.kwy, a.episodes)
  for name, who, rand, min_speed in (("ball", 0, params.BALL.rand, 0.5),
                                      ("players", None, params.PLAYER.rand, 0.2)):
    if who is None:
      n = np.vstack([residuals(data, k, rand, min_speed) for k in range(1, 6)])
    else:
      n = residuals(data, who, rand, min_speed)
    r = np.hypot(*n.T)
    print(f"{name}: {len(n)} samples; |n| mean {r.mean():.3f} (polar 0.500, square 0.765), "
          f"share |n| > 1: {(r > 1.0).mean():.4f} (polar 0, square 0.215), max |n| "
          f"{r.max():.3f}; sd per component {n.std(0).round(3)} (polar 0.408, square 0.577)")


if __name__ == "__main__":
  sys.exit(main())
