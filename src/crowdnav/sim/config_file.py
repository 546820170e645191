"""Reading a user's YAML or JSON file of settings into a typed model, with one clear error."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TypeVar

import yaml
from pydantic import BaseModel, ValidationError

M = TypeVar("M", bound=BaseModel)


def read_config_file(path: str | Path, model: type[M], error: type[ValueError], what: str) -> M:
    """The mapping in `path` (.json as JSON, anything else as YAML) validated into `model`; every
    problem (unreadable, not text, malformed, not a mapping, a bad field) raises one `error`
    naming the file and, for fields, their dotted location."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise error(f"cannot read {what} {path}: {err.strerror}") from None
    except UnicodeDecodeError:
        raise error(f"{path} is not a text file (expected YAML or JSON)") from None
    language = "JSON" if path.suffix == ".json" else "YAML"
    try:
        data = json.loads(text) if language == "JSON" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as err:
        raise error(f"{path} is not valid {language}: {err}") from None
    if not isinstance(data, dict):
        raise error(f"{path}: expected a mapping of fields at the top level")
    try:
        return model.model_validate(data)
    except ValidationError as err:
        problems = "; ".join(": ".join(filter(None, (".".join(str(p) for p in e["loc"]),
                                                     e["msg"].removeprefix("Value error, "))))
                             for e in err.errors())
        raise error(f"{path}: {problems}") from None
