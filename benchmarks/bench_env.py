"""Speed of the keepaway task's `env.step`, against bare `mj_step` on the same model.

  python benchmarks/bench_env.py [--cycles 20000] [--repeats 3] [--clock process]

Prints cycles per second and the real-time factor (simulated s / wall s), the best
of `repeats` runs, for idle players and for random valid actions (every player a
random body command, power, direction and neck turn each cycle) in every vision.
`--clock process` times with the process's CPU time instead of the wall clock: on a
loaded machine it counts only the cycles' own work.
"""

import argparse
import time

import numpy as np

import keepaway_mj  # noqa: F401  (headless MUJOCO_GL: before mujoco, which reads it on import)
import mujoco
from keepaway_mj import params, tasks
from keepaway_mj.configs import flag_type
from keepaway_mj.tasks.vision import VISIONS


CLOCKS = {"wall": time.perf_counter, "process": time.process_time}


def best_rate(run, cycles: int, repeats: int, clock=time.perf_counter) -> float:
  """Best cycles/s of `repeats` calls of run(cycles), timed by `clock`."""
  best = 0.0
  for _ in range(repeats):
    start = clock()
    run(cycles)
    best = max(best, cycles / (clock() - start))
  return best


def random_actions(players: int, count: int, rng) -> list:
  """`count` random valid actions: a uniform command 0–3 and uniform power, direction, neck."""
  return [{"command": rng.integers(0, 4, players), "power": rng.uniform(-1, 1, players),
           "direction": rng.uniform(-1, 1, players), "neck": rng.uniform(-1, 1, players)}
          for _ in range(count)]


def env_runner(vision: str, actions: str):
  env = tasks.load(vision=vision, seed=0)
  env.reset()
  players = env.task.players
  idle = tasks.no_op(players)
  random = random_actions(players, 4096, np.random.default_rng(0))
  env.step(idle)                       # compile the numba kernels outside the timing

  def run(cycles):
    if actions == "idle":
      for _ in range(cycles):
        env.step(idle)
    else:
      for i in range(cycles):
        env.step(random[i & 4095])
  return run


def bare_runner():
  env = tasks.load(seed=0)
  env.reset()
  model, data = env.physics.model.ptr, env.physics.data.ptr

  def run(cycles):
    for _ in range(cycles):
      mujoco.mj_step(model, data)
  return run


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--cycles", type=flag_type(int), default=20000)
  p.add_argument("--repeats", type=flag_type(int), default=3)
  p.add_argument("--clock", choices=CLOCKS, default="wall", help="wall or process (CPU) time")
  args = p.parse_args()
  cases = [("bare mj_step (one Euler step a cycle)", bare_runner())]
  for vision in VISIONS:
    for actions in ("idle", "random"):
      cases.append((f"env.step  vision={vision:9s} actions={actions}",
                    env_runner(vision, actions)))
  print(f"{'what':45s} {'cycles/s':>10s} {'µs/cycle':>9s} {'real-time x':>12s}")
  for name, run in cases:
    rate = best_rate(run, args.cycles, args.repeats, CLOCKS[args.clock])
    print(f"{name:45s} {rate:10.0f} {1e6 / rate:9.1f} {rate * params.TIMING.cycle_s:12.0f}")


if __name__ == "__main__":
  main()
