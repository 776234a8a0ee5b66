"""Playing the game: its settings (`game.Game`), the one episode loop (`runner.Runner`) and its recorders."""
