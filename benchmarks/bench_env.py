"""Speed of the keepaway task's `env.step`, against bare `mj_step` on the same model.

  python benchmarks/bench_env.py [--cycles 20000] [--repeats 3]

Prints cycles per second and the real-time factor (simulated s / wall s), the best
of `repeats` runs, for zero and for random actions in both vision modes.
"""

import argparse
import time

import mujoco
import numpy as np

import keepaway_mj  # noqa: F401  (headless MUJOCO_GL)
from keepaway_mj import params, tasks


def best_rate(run, cycles: int, repeats: int) -> float:
  """Best cycles/s of `repeats` calls of run(cycles)."""
  best = 0.0
  for _ in range(repeats):
    start = time.perf_counter()
    run(cycles)
    best = max(best, cycles / (time.perf_counter() - start))
  return best


def env_runner(vision: str, actions: str):
  env = tasks.load(vision=vision, seed=0)
  env.reset()
  players = env.task.players
  zero = np.zeros((players, 5))
  random = np.random.default_rng(0).uniform(-1, 1, (4096, players, 5))
  env.step(zero)                       # compile the numba kernel outside the timing

  def run(cycles):
    if actions == "zero":
      for _ in range(cycles):
        env.step(zero)
    else:
      for i in range(cycles):
        env.step(random[i & 4095])
  return run


def bare_runner():
  env = tasks.load(seed=0)
  env.reset()
  model, data = env.physics.model.ptr, env.physics.data.ptr
  substeps = params.TIMING.substeps

  def run(cycles):
    for _ in range(cycles):
      mujoco.mj_step(model, data, substeps)
  return run


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--cycles", type=int, default=20000)
  p.add_argument("--repeats", type=int, default=3)
  args = p.parse_args()
  cases = [("bare mj_step (10 substeps)", bare_runner())]
  for vision in ("full", "limited"):
    for actions in ("zero", "random"):
      cases.append((f"env.step  vision={vision:7s} actions={actions}", env_runner(vision, actions)))
  print(f"{'what':45s} {'cycles/s':>10s} {'µs/cycle':>9s} {'real-time x':>12s}")
  for name, run in cases:
    rate = best_rate(run, args.cycles, args.repeats)
    print(f"{name:45s} {rate:10.0f} {1e6 / rate:9.1f} {rate * params.TIMING.cycle_s:12.0f}")


if __name__ == "__main__":
  main()
