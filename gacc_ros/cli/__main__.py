"""`python -m gacc_ros.cli` is the `gacc` command."""

import sys

from gacc_ros.cli import main

sys.exit(main())
