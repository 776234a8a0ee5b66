"""keepaway-mj's command line from a clone: `python train.py [COMMAND] [FLAGS]`.

The same as the installed `keepaway-mj` command; see `keepaway_mj/cli.py`.
"""

import sys

from keepaway_mj.cli import main

if __name__ == "__main__":
  sys.exit(main())
