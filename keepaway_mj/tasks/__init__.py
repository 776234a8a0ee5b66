"""The dm_control keepaway task: `load(name, **overrides)` returns a `dm_env.Environment`."""

from keepaway_mj.tasks.keepaway import DEFAULTS, END_REASONS, TASKS, Environment, Keepaway, load

__all__ = ["DEFAULTS", "END_REASONS", "TASKS", "Environment", "Keepaway", "load"]
