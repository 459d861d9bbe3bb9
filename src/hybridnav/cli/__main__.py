"""``python -m hybridnav.cli``: the ``hybridnav`` command."""

import sys

from hybridnav.cli import main

sys.exit(main())
