"""crowdnav: fast batched crowd navigation simulation, environments, policies and evaluation.

Importing `crowdnav` registers the Gymnasium ids (`crowdnav/CrowdNav-v0`, ...: entry-point strings
only, `gym.make` loads the environments) and loads nothing else heavy.
"""

from __future__ import annotations

from crowdnav.registration import register_envs

__version__ = "0.1.0"

register_envs()
