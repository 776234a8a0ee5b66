"""keepaway-mj: the RoboCup 3 vs. 2 keepaway testbed on MuJoCo and dm_control."""

import os

# Headless by default: dm_control picks a GL backend when it is imported, and on a
# machine without a display the automatic choice is slow to fail.  Rendering is
# never needed for simulation; set MUJOCO_GL yourself to render.
if not (os.environ.get("MUJOCO_GL") or os.environ.get("DISPLAY")
        or os.environ.get("WAYLAND_DISPLAY")):
  os.environ["MUJOCO_GL"] = "disable"

__version__ = "0.1.0"


def _register_gymnasium() -> None:
  """Makes gymnasium.make("keepaway_mj/Keepaway-v0") work after `import keepaway_mj`."""
  import gymnasium
  if "keepaway_mj/Keepaway-v0" not in gymnasium.registry:
    gymnasium.register(id="keepaway_mj/Keepaway-v0",
                       entry_point="keepaway_mj.adapters.gym_env:KeepawayEnv")


_register_gymnasium()
