"""The `crowdnav` command line."""
