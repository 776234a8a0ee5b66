"""Views and adapters over the runner: rerun recordings of play."""
