"""Decisions: the Figure-2 policy space, the state variables and the benchmark policies."""
