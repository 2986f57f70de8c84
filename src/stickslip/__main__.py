"""``python -m stickslip``: the ``stickslip`` command (:mod:`stickslip.cli`)."""

import sys

from .cli import main

sys.exit(main())
