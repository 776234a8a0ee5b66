"""keepaway-mj command line.  Argument parsing only: the work is in keepaway_mj.experiments.

  python train.py                         # the main job (for now: the demo)
  python train.py demo --episodes 5
  python train.py benchmarks --episodes 500 --out results/benchmarks
  python train.py replay --policy hand --episodes 3 --rerun replay.rrd
"""

import argparse
import sys

import keepaway_mj  # noqa: F401  (sets MUJOCO_GL for headless runs before dm_control loads)


def positive_int(text: str) -> int:
  value = int(text)
  if value < 1:
    raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
  return value


def non_negative_int(text: str) -> int:
  value = int(text)
  if value < 0:
    raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {text}")
  return value


def add_task_flags(p: argparse.ArgumentParser) -> None:
  p.add_argument("--seed", type=non_negative_int, default=0)
  p.add_argument("--vision", choices=["full", "limited"], default="full")
  p.add_argument("--keepers", type=int, default=3)
  p.add_argument("--takers", type=int, default=2)
  p.add_argument("--region", type=float, default=20.0, help="side of the square region, m")


def parser() -> argparse.ArgumentParser:
  from keepaway_mj.experiments.benchmarks import POLICIES
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  sub = p.add_subparsers(dest="command")
  d = sub.add_parser("demo", help="play a few hand-coded episodes and print their durations")
  d.add_argument("--episodes", type=positive_int, default=5)
  d.add_argument("--policy", choices=POLICIES, default="hand")
  add_task_flags(d)
  b = sub.add_parser("benchmarks", help="evaluate hold, random, hand and hand-2005")
  b.add_argument("--episodes", type=positive_int, default=500, help="per policy")
  b.add_argument("--out", default="results/benchmarks")
  add_task_flags(b)
  r = sub.add_parser("replay", help="record episodes of a policy for the rerun viewer")
  r.add_argument("--policy", choices=POLICIES, default="hand")
  r.add_argument("--episodes", type=positive_int, default=3)
  r.add_argument("--rerun", default="replay.rrd", help="the .rrd file to write")
  r.add_argument("--spawn", action="store_true", help="also open the rerun viewer")
  add_task_flags(r)
  return p


def task_overrides(args) -> dict:
  return dict(vision=args.vision, keepers=args.keepers, takers=args.takers, region=args.region)


def main(argv=None) -> int:
  p = parser()
  args = p.parse_args(argv)
  if args.command is None:
    args = p.parse_args(["demo"])
  try:
    if args.command == "demo":
      from keepaway_mj.experiments import demo
      demo.main(args.episodes, args.seed, args.policy, **task_overrides(args))
    elif args.command == "benchmarks":
      from tqdm import tqdm
      from keepaway_mj.experiments import benchmarks
      with tqdm(total=args.episodes * len(benchmarks.POLICIES), unit="episode") as bar:
        results = benchmarks.run(args.out, args.episodes, args.seed, progress=bar,
                                 **task_overrides(args))
      print(benchmarks.table(results))
      print(f"wrote {args.out}/benchmarks.json and {args.out}/histograms.png")
    elif args.command == "replay":
      from keepaway_mj.experiments import replay
      path = replay.record(args.policy, args.episodes, args.seed, args.rerun, spawn=args.spawn,
                           **task_overrides(args))
      print(f"wrote {path}; open it with: rerun {path}")
  except ValueError as e:
    p.error(str(e))
  return 0


if __name__ == "__main__":
  sys.exit(main())
