"""``python -m hybridnav``: the ``hybridnav`` command (same arguments, same exit status)."""

import sys

from hybridnav.cli import main

if __name__ == "__main__":
    sys.exit(main())
