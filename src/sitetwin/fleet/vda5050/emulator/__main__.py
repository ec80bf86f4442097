"""``python -m sitetwin.fleet.vda5050.emulator`` = ``sitetwin robot-emulator``."""

import sys

from sitetwin.fleet.vda5050.cli import emulator_main

sys.exit(emulator_main())
