"""``python -m motorider_pin.cli``: the ``motorider`` command."""

import sys

from motorider_pin.cli.main import main

sys.exit(main())
