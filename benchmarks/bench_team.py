"""Speed of a whole team playing: the runner with every player's skills, one core.

  python benchmarks/bench_team.py [--policy hand] [--vision full] [--cycles 30000] [--repeats 3]

Prints cycles per second and the real-time factor (simulated s / wall s) of the
runner, the best of `repeats` runs, and where the time goes: the team's skills and
decisions (`Team.plan`, `carry_out`, `send` and the policy), the task (`env.step` less physics),
and the physics.
"""

import argparse
import time

import keepaway_mj  # noqa: F401  (headless MUJOCO_GL)
from keepaway_mj import params, seeding
from keepaway_mj.configs import flag_type
from keepaway_mj.decisions import policies
from keepaway_mj.play.game import Game
from keepaway_mj.play.runner import Runner
from keepaway_mj.tasks.vision import VISIONS


def runner_rate(env, team, cycles):
  """Cycles/s of the runner over at least `cycles` cycles (whole episodes)."""
  runner = Runner(env, team)
  start = time.perf_counter()
  while runner.total_cycles < cycles:
    runner.run_episode()
  return runner.total_cycles / (time.perf_counter() - start)


def breakdown(env, team, cycles):
  """Mean µs per cycle in the team (skills and decisions), in env.step and in the physics.

  The runner plays as usual; its calls into the team, the task and MuJoCo are timed.
  """
  clock = time.perf_counter
  spent = {"team": 0.0, "step": 0.0, "physics": 0.0}

  def timed(key, fn):
    def wrapper(*args):
      t = clock()
      result = fn(*args)
      spent[key] += clock() - t
      return result
    return wrapper

  team.plan, team.carry_out = timed("team", team.plan), timed("team", team.carry_out)
  team.send = timed("team", team.send)
  team.policy.decide = timed("team", team.policy.decide)
  env.step, env.physics.step = timed("step", env.step), timed("physics", env.physics.step)
  runner = Runner(env, team)
  while runner.total_cycles < cycles:
    runner.run_episode()
  for obj, names in ((team, ("plan", "carry_out", "send")), (team.policy, ("decide",)),
                     (env, ("step",)), (env.physics, ("step",))):
    for name in names:
      del obj.__dict__[name]
  scale = 1e6 / runner.total_cycles
  return (spent["team"] * scale, (spent["step"] - spent["physics"]) * scale,
          spent["physics"] * scale)


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--policy", default="hand", choices=policies.POLICIES)
  p.add_argument("--vision", default="full", choices=VISIONS)
  p.add_argument("--cycles", type=flag_type(int), default=30000)
  p.add_argument("--repeats", type=flag_type(int), default=3)
  args = p.parse_args()
  game = Game(vision=args.vision)
  env = game.task(0)
  team = game.team(policies.make(args.policy, game.keepers, game.takers,
                                 seed=seeding.derive(0, "policy")))
  runner_rate(env, team, 500)            # compile the numba kernels outside the timing
  rate = max(runner_rate(env, team, args.cycles) for _ in range(args.repeats))
  act, task, physics = breakdown(env, team, args.cycles)
  print(f"policy={args.policy} vision={args.vision}: {rate:.0f} cycles/s, "
        f"{rate * params.TIMING.cycle_s:.0f}x real time ({1e6 / rate:.1f} µs/cycle)")
  print(f"  in the runner: team {act:.1f} µs, env.step without physics {task:.1f} µs, "
        f"physics (one mj_step and the collisions) {physics:.1f} µs")


if __name__ == "__main__":
  main()
