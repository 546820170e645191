"""Named settings shipped as YAML, validated into `SimConfig`, with dotted-key overrides."""

from __future__ import annotations

from importlib import resources
from typing import Any

import yaml
from pydantic import ValidationError

from crowdnav.sim.config import SECTIONS, SimConfig


class ConfigError(ValueError):
    """A preset, override or config file that does not describe a valid setting."""


def preset_names() -> list[str]:
    """The names of the shipped settings."""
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
    """Set dotted keys in a nested dict (a copy). An override that gives a component section
    another type (`scenario.type=corridor`, or `human_model=linear`) keeps only the fields of the
    old section that the new type also has."""
    out = yaml.safe_load(yaml.safe_dump(data))
    for key, value in overrides.items():
        section, retyped = (key[: -len(".type")], value) if key.endswith(".type") else (key, value)
        if section in SECTIONS and (key != section or not isinstance(value, dict)):
            _retype(out, section, retyped)
            if key == section and isinstance(value, str):
                continue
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


def _retype(data: dict[str, Any], section: str, new_type: Any) -> None:
    """Give the component section at dotted `section` of `data` the type `new_type`, in place,
    keeping the old fields the new type's config also has (an unknown type is left for validation
    to name)."""
    *parents, leaf = section.split(".")
    node = data
    for part in parents:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            return
    old = node.get(leaf)
    old = {"type": old} if isinstance(old, str) else old if isinstance(old, dict) else {}
    registry = SECTIONS[section]
    if old.get("type", registry.default) == new_type:
        return
    try:
        fields = registry.config_model(new_type).model_fields if isinstance(new_type, str) else {}
    except ValueError:
        fields = {}
    node[leaf] = {"type": new_type, **{k: v for k, v in old.items() if k in fields and k != "type"}}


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
