"""Named settings shipped as YAML, validated into `SimConfig`, with dotted-key overrides."""

from __future__ import annotations

from importlib import resources
from typing import Any

import yaml
from pydantic import ValidationError

from crowdnav.sim.config import SimConfig


class ConfigError(ValueError):
    """A preset, override or config file that does not describe a valid setting."""


def preset_names() -> list[str]:
    return sorted(p.name[:-5] for p in resources.files(__package__).iterdir() if p.name.endswith(".yaml"))


def _read_preset(name: str) -> dict[str, Any]:
    if name not in preset_names():
        raise ConfigError(f"unknown preset {name!r}; choose one of {preset_names()}")
    return yaml.safe_load(resources.files(__package__).joinpath(f"{name}.yaml").read_text()) or {}


def parse_override(text: str) -> tuple[str, Any]:
    """'scenario.num_humans=10' -> ('scenario.num_humans', 10); values are read as YAML."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"override {text!r} is not of the form key=value")
    return key.strip(), yaml.safe_load(value)


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Set dotted keys in a nested dict (a copy)."""
    out = yaml.safe_load(yaml.safe_dump(data))
    for key, value in overrides.items():
        node = out
        *parents, leaf = key.split(".")
        for part in parents:
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise ConfigError(f"override {key!r}: {part!r} is not a section")
            node = child
        node[leaf] = value
    return out


def validate(data: dict[str, Any], source: str) -> SimConfig:
    """SimConfig from a dict; errors name each bad field and what it accepts."""
    try:
        return SimConfig.model_validate(data)
    except ValidationError as err:
        lines = []
        for e in err.errors():
            field = ".".join(str(p) for p in e["loc"])
            message = e["msg"].removeprefix("Value error, ")
            lines.append(f"  {field}: {message}" if field else f"  {message}")
        raise ConfigError(f"invalid config from {source}:\n" + "\n".join(lines)) from None


def load_preset(name: str = "crowdnav", overrides: dict[str, Any] | None = None) -> SimConfig:
    """The named preset with `overrides` ({'robot.visible': True, ...}) applied."""
    return validate(apply_overrides(_read_preset(name), overrides or {}), f"preset {name!r}")
