"""crowdnav: fast batched crowd navigation simulation, environments, policies and evaluation.

Importing `crowdnav` loads nothing heavy; `import crowdnav.envs` registers the Gymnasium ids
(`crowdnav/CrowdNav-v0`, ...), and `gym.make("crowdnav.envs:crowdnav/CrowdNav-v0")` works without it.
"""

from __future__ import annotations

__version__ = "0.1.0"
