"""Replays the server's own sees into our world model and reports its errors against the truth.

  python scripts/replay_server_sees.py GAME.rcg KA.kwy MSGDIR --episodes 50 [--save extract.npz]
  python scripts/replay_server_sees.py --extract extract.npz

The game must come from `server/run.py --vision quantised --game-log --player-log MSGDIR`
(the framework's players, each logging every message the server sent it).  Our team's world
model runs once on the server's sees and once on our own quantised vision's sees of the same
true states, at the same cycles; see `keepaway_mj.experiments.see_replay`.
"""

import argparse

from keepaway_mj.experiments import see_replay


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("rcg", nargs="?", help="the server's game log (.rcg, text, version 5)")
  p.add_argument("kwy", nargs="?", help="its keepaway episode log (.kwy)")
  p.add_argument("msg", nargs="?", help="the players' message logs (keeper1.msg .. taker2.msg)")
  p.add_argument("--episodes", type=int, default=50, help="episodes to replay (default 50)")
  p.add_argument("--extract", help="replay this saved extract instead of the logs")
  p.add_argument("--save", help="also save the episodes read as an extract (.npz)")
  p.add_argument("--policy", default="hand-2005", help="the keepers' policy in the log")
  args = p.parse_args()
  try:
    if args.extract:
      data = see_replay.load(args.extract)
    elif args.rcg and args.kwy and args.msg:
      if args.episodes < 1:
        raise ValueError(f"--episodes must be at least 1, got {args.episodes}")
      data = see_replay.read(args.rcg, args.kwy, args.msg, args.episodes)
      print(f"{len(data['cycle']):,} cycles; {data['far_players']:,} players seen without "
            f"a team or number left out")
      if args.save:
        see_replay.save(args.save, data)
    else:
      p.error("give a game log, its .kwy and the message logs' folder, or --extract")
    print(see_replay.format_report(see_replay.replay(data, args.policy)))
  except (OSError, ValueError) as e:
    p.exit(2, f"error: {e}\n")


if __name__ == "__main__":
  main()
