"""Replays the real soccer server's game log into our team and reports where the commands agree.

  python scripts/replay_server_log.py GAME.rcg KA.kwy --episodes 400 [--save extract.npz]
  python scripts/replay_server_log.py --extract extract.npz

The log must come from the framework's players under `fullstate` (exact vision for all), 3v2
on 20 m, `server::game_logging=1 server::game_log_version=5 server::game_log_compression=0`,
with its `.kwy` (`server::keepaway_logging=1`).  See `keepaway_mj.experiments.server_replay`.
"""

import argparse

from keepaway_mj.experiments import server_replay


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("rcg", nargs="?", help="the server's game log (.rcg, text, version 5)")
  p.add_argument("kwy", nargs="?", help="its keepaway episode log (.kwy)")
  p.add_argument("--episodes", type=int, default=400, help="episodes to replay (default 400)")
  p.add_argument("--extract", help="replay this saved extract instead of a game log")
  p.add_argument("--save", help="also save the episodes read as an extract (.npz)")
  p.add_argument("--policy", default="hand-2005", help="the keepers' policy in the log")
  args = p.parse_args()
  try:
    if args.extract:
      data = server_replay.load(args.extract)
    elif args.rcg and args.kwy:
      if args.episodes < 1:
        raise ValueError(f"--episodes must be at least 1, got {args.episodes}")
      data = server_replay.read_game_log(args.rcg, args.kwy, args.episodes)
      if args.save:
        server_replay.save(args.save, data)
    else:
      p.error("give a game log and its .kwy, or --extract")
    print(server_replay.format_report(server_replay.replay(data, args.policy)))
  except (OSError, ValueError) as e:
    p.exit(2, f"error: {e}\n")      # bad input, as argparse exits for a bad flag


if __name__ == "__main__":
  main()
