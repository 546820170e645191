"""crowdnav: fast batched crowd navigation simulation, environments, policies and evaluation."""

from __future__ import annotations

__version__ = "0.1.0"

from crowdnav.envs import register_envs

register_envs()
