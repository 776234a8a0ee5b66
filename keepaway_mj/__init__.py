"""keepaway-mj: the RoboCup 3 vs. 2 keepaway testbed on MuJoCo and dm_control."""

from keepaway_mj import headless

headless.choose()       # before anything imports mujoco

__version__ = "0.1.0"


def _register_gymnasium() -> None:
  """Makes gymnasium.make("keepaway_mj/Keepaway-v0") work after `import keepaway_mj`."""
  import gymnasium
  if "keepaway_mj/Keepaway-v0" not in gymnasium.registry:
    gymnasium.register(id="keepaway_mj/Keepaway-v0",
                       entry_point="keepaway_mj.adapters.gym_env:KeepawayEnv")


_register_gymnasium()
