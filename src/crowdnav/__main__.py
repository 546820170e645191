"""`python -m crowdnav`: the crowdnav command."""

from crowdnav.cli.main import run

run()
