"""`python -m crowdnav`: the crowdnav command."""

import sys

from crowdnav.cli.main import main

sys.exit(main())
