"""keepaway-mj: the RoboCup 3 vs. 2 keepaway testbed on MuJoCo and dm_control."""

import os

# Headless by default: dm_control picks a GL backend when it is imported, and on a
# machine without a display the automatic choice is slow to fail.  Rendering is
# never needed for simulation; set MUJOCO_GL yourself to render.
if not (os.environ.get("MUJOCO_GL") or os.environ.get("DISPLAY")
        or os.environ.get("WAYLAND_DISPLAY")):
  os.environ["MUJOCO_GL"] = "disable"

__version__ = "0.1.0"
