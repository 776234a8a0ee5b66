"""keepaway-mj's command line from a clone: `python train.py [COMMAND] [FLAGS]`.

The same as the installed `keepaway-mj` command; see `keepaway_mj/cli.py`.
"""

import os
import signal
import sys


def _interrupted_while_loading(signum, frame):
  # Ctrl-C while the modules load: as quiet as `main` is later.  Exit at once, since a
  # KeyboardInterrupt raised inside an extension module's initialisation comes out as
  # another error, with a traceback.  Nothing has been written yet.
  print("interrupted", file=sys.stderr, flush=True)
  os._exit(130)


if __name__ == "__main__":
  signal.signal(signal.SIGINT, _interrupted_while_loading)
  from keepaway_mj.cli import main
  signal.signal(signal.SIGINT, signal.default_int_handler)
  sys.exit(main())
