"""Experiments: runs of the keepaway task that write or print their results."""
