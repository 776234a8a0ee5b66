"""keepaway-mj command line.  Argument parsing only: the work is in keepaway_mj.experiments.

  python train.py              # the main job (for now: the demo)
  python train.py demo --episodes 5 --seed 0 --vision full
"""

import argparse
import sys

import keepaway_mj  # noqa: F401  (sets MUJOCO_GL for headless runs before dm_control loads)
from keepaway_mj.experiments import demo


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


def parser() -> argparse.ArgumentParser:
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  sub = p.add_subparsers(dest="command")
  d = sub.add_parser("demo", help="play a few episodes of scripted play and print their durations")
  d.add_argument("--episodes", type=positive_int, default=5)
  d.add_argument("--seed", type=non_negative_int, default=0)
  d.add_argument("--vision", choices=["full", "limited"], default="full")
  d.add_argument("--keepers", type=int, default=3)
  d.add_argument("--takers", type=int, default=2)
  d.add_argument("--region", type=float, default=20.0)
  return p


def main(argv=None) -> int:
  p = parser()
  args = p.parse_args(argv)
  if args.command is None:
    args = p.parse_args(["demo"])
  try:
    demo.main(args.episodes, args.seed, vision=args.vision, keepers=args.keepers,
              takers=args.takers, region=args.region)
  except ValueError as e:
    p.error(str(e))
  return 0


if __name__ == "__main__":
  sys.exit(main())
