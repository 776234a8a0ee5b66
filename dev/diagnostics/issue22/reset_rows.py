"""A server episode's last row in `server_replay.read_game_log` is the end cycle's show, which
already holds the coach's reset (the referee resets within the cycle): not a state of that
episode.  `drop_reset(data)` removes it, so that statistics over moves compare with ours."""
import numpy as np


def drop_reset(data: dict) -> dict:
  ep = data['episode']
  keep = np.ones(len(ep), bool)
  keep[:-1] = ep[1:] == ep[:-1]
  keep[-1] = False
  return {k: v[keep] for k, v in data.items()}
