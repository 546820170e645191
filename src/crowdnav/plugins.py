"""Third-party components, loaded from the `crowdnav.plugins` entry-point group.

A package adds components by naming, in its metadata, a module that registers them when imported
or a callable that registers them when called:

    [project.entry-points."crowdnav.plugins"]
    boids = "crowdnav_boids"                  # a module: imported
    more = "crowdnav_boids.extra:register"    # a callable: called with no arguments

Every registry lookup (`crowdnav.sim.registry.Registry`) loads them first, once per process, so
the command line, the Python API and every sweep worker (a fresh process or a Ray task) find
them by name. This module imports nothing of crowdnav: it sits below every layer.
"""

from __future__ import annotations

import inspect
from importlib.metadata import EntryPoint, entry_points

GROUP = "crowdnav.plugins"

_loaded: list[EntryPoint] | None = None  # the plugins loaded so far; None before the first load


class PluginError(ImportError):
    """A plugin that could not be loaded."""


def load_plugins() -> list[EntryPoint]:
    """Load every plugin of the entry-point group once (later calls return the same list)."""
    global _loaded
    if _loaded is not None:
        return _loaded
    _loaded = []  # (set first: a plugin that looks a component up while it loads does not recurse)
    for entry in sorted(entry_points(group=GROUP), key=lambda e: e.name):
        if any(e.name == entry.name and e.value == entry.value for e in _loaded):
            continue  # (one distribution seen twice on the path)
        try:
            target = entry.load()
            if callable(target) and not inspect.ismodule(target):
                target()
        except Exception as err:
            raise PluginError(f"crowdnav plugin {entry.name!r} ({entry.value}) failed to load: "
                              f"{type(err).__name__}: {err}") from err
        _loaded.append(entry)
    return _loaded


def loaded_plugins() -> list[str]:
    """'name = value' of each plugin loaded (for `crowdnav components`)."""
    return [f"{e.name} = {e.value}" for e in load_plugins()]
