"""The first run's cost: `keepaway-mj benchmarks --episodes 5` on a cold kernel cache, then warm.

Each source tree (this checkout, and any given with --tree, e.g. a `git worktree` of an older
commit) runs in a fresh interpreter with an empty cache folder of its own; the trees take turns,
`--repeats` times, so a busy machine weighs on each alike.  Wall and CPU time (the child's user
+ system) are given, with the load average before each run.

  python benchmarks/bench_compile.py --tree OLD=/path/to/old/checkout --repeats 2
"""

import argparse
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent.parent
COMMAND = ("from keepaway_mj import cli; raise SystemExit(cli.main(['benchmarks', '--episodes', "
           "'5', '--out', {out!r}]))")


def run_once(tree: pathlib.Path, cache: pathlib.Path, out: pathlib.Path) -> dict:
  """One `benchmarks --episodes 5` of `tree` with its kernels cached in `cache`."""
  env = {k: v for k, v in os.environ.items() if k not in ("KEEPAWAY_MJ_CACHE_DIR", "PYTHONPATH")}
  # NUMBA_CACHE_DIR is the one cache variable every version honours (numba's own).
  env.update(PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(cache), MUJOCO_GL="disable")
  load = os.getloadavg()[0]
  before = resource.getrusage(resource.RUSAGE_CHILDREN)
  start = time.perf_counter()
  subprocess.run([sys.executable, "-c", COMMAND.format(out=str(out))], env=env, cwd=out.parent,
                 check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
  wall = time.perf_counter() - start
  after = resource.getrusage(resource.RUSAGE_CHILDREN)
  cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
  return {"wall_s": wall, "cpu_s": cpu, "load_before": load}


def main() -> None:
  parser = argparse.ArgumentParser(description=__doc__,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
  parser.add_argument("--tree", action="append", default=[], metavar="NAME=PATH",
                      help="another source tree to time beside this checkout")
  parser.add_argument("--repeats", type=int, default=1)
  args = parser.parse_args()
  trees = {"this checkout": HERE}
  for item in args.tree:
    name, _, path = item.partition("=")
    if not (pathlib.Path(path) / "keepaway_mj").is_dir():
      parser.error(f"--tree {item!r}: no keepaway_mj package in {path}")
    trees[name] = pathlib.Path(path).resolve()
  print(f"{os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at the start")
  print(f"{'tree':16} {'run':>3} {'cold wall s':>11} {'cold CPU s':>10} {'warm wall s':>11} "
        f"{'warm CPU s':>10} {'load':>5}")
  for k in range(args.repeats):
    for name, tree in trees.items():
      with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        cold = run_once(tree, tmp / "cache", tmp / "cold")
        warm = run_once(tree, tmp / "cache", tmp / "warm")
      print(f"{name:16} {k:3d} {cold['wall_s']:11.1f} {cold['cpu_s']:10.1f} "
            f"{warm['wall_s']:11.1f} {warm['cpu_s']:10.1f} {cold['load_before']:5.2f}", flush=True)


if __name__ == "__main__":
  main()
