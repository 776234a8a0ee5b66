"""keepaway-mj's command line from a clone: `python train.py [COMMAND] [FLAGS]`.

The same as the installed `keepaway-mj` command; see `keepaway_mj/cli.py`.
"""

import sys

if __name__ == "__main__":
  try:
    from keepaway_mj.cli import main
  except KeyboardInterrupt:       # Ctrl-C while the modules load: as quiet as `main` is later
    print("interrupted", file=sys.stderr)
    sys.exit(130)
  sys.exit(main())
