"""keepaway-mj: the RoboCup 3 vs. 2 keepaway testbed on MuJoCo and dm_control."""

import pathlib
import tomllib
from importlib import metadata

from keepaway_mj import headless

headless.choose()       # before anything imports mujoco


def _version() -> str:
  """This code's version: its checkout's pyproject.toml, else the installed package's metadata.

  The checkout comes first because the metadata may be another tree's (PYTHONPATH over an
  install) or stale (an editable install whose pyproject has since changed).
  """
  pyproject = pathlib.Path(__file__).resolve().parent.parent / "pyproject.toml"
  if pyproject.is_file():
    project = tomllib.loads(pyproject.read_text()).get("project", {})
    if project.get("name") == "keepaway-mj":
      return project["version"]
  try:
    return metadata.version("keepaway-mj")
  except metadata.PackageNotFoundError:     # neither a checkout nor installed: a copied folder
    return "0+unknown"


__version__ = _version()


def _register_gymnasium() -> None:
  """Makes gymnasium.make("keepaway_mj/Keepaway-v6") work after `import keepaway_mj`."""
  import gymnasium
  if "keepaway_mj/Keepaway-v6" not in gymnasium.registry:
    gymnasium.register(id="keepaway_mj/Keepaway-v6",
                       entry_point="keepaway_mj.adapters.gym_env:KeepawayEnv")


_register_gymnasium()
