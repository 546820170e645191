"""Registries of swappable components, so that a setting or a third-party package can pick any of
them by name.

Every component kind (human model, scenario, kinematics, reward, termination, observation,
policy) has one `Registry`, and every component registers the same way: with the pydantic model
of its config section, whose `type` names it, and a factory that builds it from that section:

    class BoidsConfig(ComponentConfig):
        type: Literal["boids"] = "boids"
        cohesion: float = 1.0

    @HUMAN_MODELS.register(BoidsConfig)
    def make_boids(config: BoidsConfig) -> HumanModel: ...

A setting then names it as `human_model: {type: boids, cohesion: 2.0}` (or just `boids`). A
component without fields registers `plain_config("name", "what it is")`. Third-party packages do
this from a module named in the `crowdnav.plugins` entry-point group (`crowdnav.plugins`), which
every lookup here loads first.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Generic, Literal, TypeVar

from pydantic import BaseModel, ConfigDict, create_model

from crowdnav.plugins import load_plugins

T = TypeVar("T")
F = TypeVar("F", bound=Callable[..., Any])


class ComponentConfig(BaseModel):
    """A typed config section naming its component by `type`; subclasses fix `type` with a Literal."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    type: str


def plain_config(name: str, doc: str | None) -> type[ComponentConfig]:
    """The config section of a component without fields of its own."""
    model = create_model(f"{name.title().replace('_', '')}Config", __base__=ComponentConfig,
                         type=(Literal[name], name))  # type: ignore[arg-type]  # (a Literal of a name known at run time)
    model.__doc__ = doc
    return model


def component_name(config: type[ComponentConfig]) -> str:
    """The name a config model gives its component: the default of its `type`."""
    name = config.model_fields["type"].default
    if not isinstance(name, str) or not name:
        raise TypeError(f"{config.__name__}.type needs a default naming the component, e.g. Literal['x'] = 'x'")
    return name


class Registry(Generic[T]):
    """Names -> (config model, factory) of one component kind.

    Args:
        kind: what the components are, for messages ("human model").
        default: the type a section without `type` means (None: it must name one).
    """

    def __init__(self, kind: str, default: str | None = None) -> None:
        self.kind = kind
        self.default = default
        self._configs: dict[str, type[ComponentConfig]] = {}
        self._factories: dict[str, Callable[..., T]] = {}
        REGISTRIES[kind] = self

    def register(self, config: type[ComponentConfig]) -> Callable[[F], F]:
        """Decorator: register `factory` under the name of `config` (a name registered again is
        replaced, so a plugin may override a built-in)."""
        name = component_name(config)

        def decorate(factory: F) -> F:
            self._configs[name] = config
            self._factories[name] = factory
            return factory

        return decorate

    def names(self) -> list[str]:
        """The registered names (plugins loaded first)."""
        load_plugins()
        return sorted(self._factories)

    def check(self, name: str) -> str:
        """`name` if registered, else a ValueError naming the choices."""
        if name not in self.names():
            raise ValueError(f"unknown {self.kind} {name!r}; choose one of {self.names()}")
        return name

    def config_model(self, name: str) -> type[ComponentConfig]:
        """The config model of the component `name`."""
        return self._configs[self.check(name)]

    def parse(self, value: Any) -> ComponentConfig:
        """The config of `value`: a config instance, a name, or a mapping whose `type` (else the
        registry's default) names a registered component; other keys must be its fields."""
        if isinstance(value, ComponentConfig):
            self.check(value.type)
            return value
        if isinstance(value, str):
            value = {"type": value}
        if not isinstance(value, dict) or ("type" not in value and self.default is None):
            raise ValueError(f"a {self.kind} is a name or a mapping with a 'type' key (one of {self.names()})")
        name = value.get("type", self.default)
        if not isinstance(name, str):
            raise ValueError(f"a {self.kind}'s type is a name, one of {self.names()}; got {name!r}")
        model = self.config_model(name)
        unknown = sorted(set(value) - set(model.model_fields))
        if unknown:
            fields = sorted(set(model.model_fields) - {"type"})
            raise ValueError(f"{', '.join(map(repr, unknown))} {'is not a field' if len(unknown) == 1 else 'are not fields'} "
                             f"of the {self.kind} {name!r} (its fields: {', '.join(fields) or 'none'})")
        return model.model_validate(value)

    def build(self, config: ComponentConfig | str | dict[str, Any], *args: Any, **kwargs: Any) -> T:
        """The component of a config (or a name, with its defaults), from its factory."""
        config = self.parse(config)
        return self._factories[config.type](config, *args, **kwargs)


REGISTRIES: dict[str, Registry[Any]] = {}  # every component kind's registry, by kind
