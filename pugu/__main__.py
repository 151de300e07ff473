"""``python -m pugu``: the command line."""

from __future__ import annotations

import sys

from pugu.cli import main

sys.exit(main())
