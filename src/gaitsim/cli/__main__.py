"""python -m gaitsim.cli: the same as the gaitsim command."""

import sys

from gaitsim.cli import main

sys.exit(main())
