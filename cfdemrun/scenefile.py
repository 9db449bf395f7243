"""What every family's scene shares: the strict pydantic base, one-line validation errors, YAML
files read with one-line errors, and the --set key.path=value overrides."""
from __future__ import annotations

import re
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from cfdemrun.errors import SceneError


class Strict(BaseModel):
    """Every scene model: unknown keys refused, values frozen once validated."""

    # NaN and infinity are refused even where a field has no bounds: no field means them.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)


def name_field(default: str):
    """A scene's name: it names the run directory, so letters, digits and . _ - only."""
    return Field(default, min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.-]+$")


def pressure_solver_field(default: str):
    """The coupled scenes' p_rgh solver (its type is Literal["GAMG", "PCG"])."""
    return Field(default, description="p_rgh solver, to the same tolerances: GAMG (multigrid, DIC smoother) or "
                                      "PCG with DIC")


def pressure_tolerance_field(default: float):
    """The coupled scenes' p_rgh tolerance."""
    return Field(default, gt=0, le=1e-3,
                 description="absolute residual of the last p_rgh solve of each CFD step (p_rghFinal); the others "
                             "stop at 1 % of their initial residual")


_NAMES_ITS_FIELD = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*: ")


def format_validation_error(exc: ValidationError) -> list[str]:
    """One line per problem: 'dotted.field: what is wrong (got VALUE)'."""
    lines = []
    for err in exc.errors():
        loc = ".".join(str(p) for p in err["loc"]) or "scene"
        msg = err["msg"].removeprefix("Value error, ")
        if _NAMES_ITS_FIELD.match(msg):  # a cross-field check: its lines name their fields
            lines.extend(msg.split("\n"))
            continue
        got = err.get("input")
        got_txt = "" if err["type"] == "missing" or isinstance(got, dict) else f" (got {got!r})"
        lines.append(f"{loc}: {msg}{got_txt}")
    return lines


def leaves(data: dict, prefix: str = ""):
    """(dotted path, value) of every leaf of a nested dict (an empty dict is a leaf)."""
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            yield from leaves(value, path + ".")
        else:
            yield path, value


def value_at(data: dict, path: str, default):
    """The value at a dotted path of a nested dict, or default where the path is absent."""
    value = data
    for part in path.split("."):
        if not isinstance(value, dict) or part not in value:
            return default
        value = value[part]
    return value


def changed_fields(old: dict, new: dict) -> list[str]:
    """The dotted fields in which two scene dicts differ, a field present in only one included
    (a scene written before a field existed)."""
    missing = object()
    return sorted({path for path, _ in [*leaves(old), *leaves(new)]
                   if value_at(old, path, missing) != value_at(new, path, missing)})


def deep_merge(base: dict, override: dict) -> dict:
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def parse_value(text: str):
    """A --set value: YAML scalars and lists, with numbers like '1e-6' read as numbers."""
    try:
        return float(text) if _looks_numeric(text) else yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def _looks_numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return not text.strip().lstrip("+-").isdigit()


def coerce_numbers(value):
    """PyYAML reads '1e-6' as a string: turn such strings into floats, recursively."""
    if isinstance(value, dict):
        return {k: coerce_numbers(v) for k, v in value.items()}
    if isinstance(value, list):
        return [coerce_numbers(v) for v in value]
    if isinstance(value, str) and _looks_numeric(value):
        return float(value)
    return value


def apply_sets(data: dict, assignments: list[str]) -> dict:
    """Apply 'a.b.c=value' overrides; a malformed one is a SceneError."""
    problems = []
    for item in assignments:
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            problems.append(f"--set {item!r}: expected key.path=value")
            continue
        nested: dict = {}
        cursor = nested
        parts = key.strip().split(".")
        for part in parts[:-1]:
            cursor = cursor.setdefault(part, {})
        cursor[parts[-1]] = parse_value(raw)
        data = deep_merge(data, nested)
    if problems:
        raise SceneError(problems)
    return data


def read_yaml_file(path: str | Path, what: str):
    """The YAML document of a user's file; one-line SceneError if it is missing, unreadable,
    not UTF-8 text or not YAML."""
    path = Path(path)
    if not path.exists():
        raise SceneError([f"{what}: {path} does not exist"])
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise SceneError([f"{what}: {path} is not UTF-8 text"]) from None
    except OSError as exc:
        raise SceneError([f"{what}: {path} cannot be read ({exc.strerror or exc.__class__.__name__})"]) from None
    except yaml.YAMLError as exc:
        raise SceneError([f"{what}: {path} is not valid YAML ({exc.__class__.__name__})"]) from None
