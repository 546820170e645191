"""Registries of swappable components (DESIGN.md §4), so that a config or a third-party package
can pick any of them by name.

A component kind (human model, scenario, kinematics, reward, termination, observation) has one
`Registry`. An entry is a name, a factory and, for kinds configured by a typed section
(`reward: {type: crowdnav, ...}`), the pydantic model of that section. Third-party packages
register from their own code:

    @HUMAN_MODELS.register("boids", BoidsConfig)
    def make_boids(config: BoidsConfig) -> HumanModel: ...
"""

from __future__ import annotations

from typing import Any, Callable, Generic, TypeVar

from pydantic import BaseModel, ConfigDict

T = TypeVar("T")
F = TypeVar("F", bound=Callable[..., Any])


class ComponentConfig(BaseModel):
    """A typed config section naming its component by `type`; subclasses fix `type` with a Literal."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    type: str


class Registry(Generic[T]):
    """Names -> factories of one component kind (and their config models where configured)."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._factories: dict[str, Callable[..., T]] = {}
        self._configs: dict[str, type[ComponentConfig]] = {}

    def register(self, name: str, config: type[ComponentConfig] | None = None) -> Callable[[F], F]:
        """Decorator: register `factory` under `name` (re-registering the same name replaces it)."""

        def decorate(factory: F) -> F:
            self._factories[name] = factory
            if config is not None:
                self._configs[name] = config
            return factory

        return decorate

    def names(self) -> list[str]:
        return sorted(self._factories)

    def check(self, name: str) -> str:
        """`name` if registered, else a ValueError naming the choices."""
        if name not in self._factories:
            raise ValueError(f"unknown {self.kind} {name!r}; choose one of {self.names()}")
        return name

    def parse(self, value: Any, default: str | None = None) -> ComponentConfig:
        """The config model of `value`: a config instance, or a mapping whose `type` (else `default`)
        names a registered section."""
        if isinstance(value, ComponentConfig):
            return value
        if not isinstance(value, dict) or ("type" not in value and default is None):
            raise ValueError(f"a {self.kind} section is a mapping with a 'type' key (one of {sorted(self._configs)})")
        name = value.get("type", default)
        if not isinstance(name, str) or name not in self._configs:
            raise ValueError(f"unknown {self.kind} type {name!r}; choose one of {sorted(self._configs)}")
        return self._configs[name].model_validate(value)

    def build(self, name_or_config: str | ComponentConfig, *args: Any, **kwargs: Any) -> T:
        """Call the factory registered for a name (with `args`) or for a config's type (with the config)."""
        if isinstance(name_or_config, ComponentConfig):
            return self._factories[self.check(name_or_config.type)](name_or_config, *args, **kwargs)
        return self._factories[self.check(name_or_config)](*args, **kwargs)
