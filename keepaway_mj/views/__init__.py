"""Views over the runner: rerun recordings of play, and frames and videos from MuJoCo's renderer."""
