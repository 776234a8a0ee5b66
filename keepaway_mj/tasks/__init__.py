"""The dm_control keepaway task: `load(name, **overrides)` returns a `dm_env.Environment`."""

from keepaway_mj.tasks.keepaway import DEFAULTS, TASKS, Environment, Keepaway, load, no_op

__all__ = ["DEFAULTS", "TASKS", "Environment", "Keepaway", "load", "no_op"]
