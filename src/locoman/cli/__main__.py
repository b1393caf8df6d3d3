"""``python -m locoman.cli``: the ``locoman`` command."""

import sys

from locoman.cli import main

sys.exit(main())
