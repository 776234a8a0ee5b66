"""The files a run reads back, each with its validation: checkpoints, curves, `.kwy` logs, run folders."""
