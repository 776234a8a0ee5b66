"""How robust the harness's see clocks are: N short logged server games (Always Hold, quantised),
each player's see clock read from its message log (`see_replay.see_clocks`), against the
shipped see-replay extract's, which our vision is tested against.  `--busy K` keeps K busy
loops running beside the games.  Session 18.

  python dev/diagnostics/issue22/see_clock_runs.py --runs 6 --busy 0 --out /tmp/clocks
"""
import argparse, json, multiprocessing, os, subprocess, sys

import numpy as np

from keepaway_mj.experiments import see_replay

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXTRACT = os.path.join(REPO, "tests", "data", "server_quantised_hand2005_sees.npz")


def spin():
  while True:
    pass


def main():
  p = argparse.ArgumentParser(description=__doc__)
  p.add_argument("--runs", type=int, default=6)
  p.add_argument("--episodes", type=int, default=6)
  p.add_argument("--busy", type=int, default=0)
  p.add_argument("--out", required=True)
  p.add_argument("--bin", help="server/run.py --bin (default its own)")
  args = p.parse_args()
  reference = see_replay.see_clocks(see_replay.load(EXTRACT), min_cycles=100)
  busy = [multiprocessing.Process(target=spin, daemon=True) for _ in range(args.busy)]
  for b in busy:
    b.start()
  rows = []
  try:
    for r in range(args.runs):
      out = os.path.join(args.out, f"run{r}")
      cmd = [sys.executable, os.path.join(REPO, "server", "run.py"), "--policy", "hold",
             "--episodes", str(args.episodes), "--out", out, "--game-log",
             "--player-log", os.path.join(out, "msg"), "--timeout", "300"]
      cmd += ["--bin", args.bin] if args.bin else []
      subprocess.run(cmd, check=True, capture_output=True)
      with open(os.path.join(out, "run.json")) as f:
        run = json.load(f)
      data = see_replay.read(os.path.join(out, "keepaway.rcg"), os.path.join(out, "keepaway.kwy"),
                             os.path.join(out, "msg"), args.episodes - 2)
      try:
        clocks = see_replay.see_clocks(data, min_cycles=20, agree=0.9)   # a missed cycle moves a see
        verdict = {"keepers_share": len({tuple(clocks[:, k]) for k in range(3)}) == 1,
                   "takers_share": len({tuple(clocks[:, k]) for k in (3, 4)}) == 1,
                   "as_reference": see_replay.clock_rotations(clocks)
                   == see_replay.clock_rotations(reference),
                   "clocks": clocks.T.tolist()}
      except ValueError as e:
        verdict = {"error": str(e)}
      c = run.get("connected_s", {})
      verdict["takers_after_keepers_s"] = round(c["takers"] - c["keepers"], 3) if c else None
      verdict["connected_s"] = c
      verdict["missed_cycles"] = run.get("missed_cycles")
      rows.append(verdict)
      print(r, json.dumps(verdict), flush=True)
  finally:
    for b in busy:
      b.terminate()
  same = sum(v.get("as_reference", False) for v in rows)
  print(f"{same}/{len(rows)} runs as the reference (busy loops {args.busy})")


if __name__ == "__main__":
  main()
