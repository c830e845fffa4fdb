"""Config validation with one-line errors, and the fidelity preset in force."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from sievedem.core.preset import preset

if TYPE_CHECKING:  # imported where it validates: a case job reads config helpers only
    import jsonschema

_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml: 10x faster


class ConfigError(ValueError):
    """A config value is missing, unknown or out of range."""


def _key(path) -> str:
    """`a.b[2].c` for the path of a value in the config."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else f".{part}"
    return text.lstrip(".") or "<top level>"


def _allowed(error: jsonschema.ValidationError) -> str:
    """What the schema allows, in words, for the failed keyword."""
    v, s = error.validator, error.validator_value
    words = {
        "enum": lambda: "one of " + ", ".join(map(str, s)),
        "minimum": lambda: f">= {s}",
        "exclusiveMinimum": lambda: f"> {s}",
        "maximum": lambda: f"<= {s}",
        "exclusiveMaximum": lambda: f"< {s}",
        "type": lambda: f"of type {s}",
        "minItems": lambda: f"a list of at least {s} item(s)",
        "maxItems": lambda: f"a list of at most {s} item(s)",
        "uniqueItems": lambda: "a list without repeated items",
        "multipleOf": lambda: f"a multiple of {s}",
    }
    text = words.get(v, lambda: error.message)()
    description = error.schema.get("description")
    return f"{text} ({description})" if description else text


def format_error(error: jsonschema.ValidationError) -> str:
    """One line: the key, the bad value and what is allowed."""
    if error.validator == "anyOf" and error.context:  # the alternative of the value's own type
        relevant = [e for e in error.context if e.validator != "type"] or list(error.context)
        from jsonschema.exceptions import best_match

        return format_error(best_match(relevant))
    path = list(error.absolute_path)
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(known))
        keys = ", ".join(_key([*path, k]) for k in unknown)
        return f"config error: unknown key {keys}: allowed keys here are {', '.join(known)}"
    if error.validator == "required":
        missing = error.message.split("'")[1]
        return f"config error: {_key([*path, missing])} is missing: it is required"
    value = json.dumps(error.instance) if not isinstance(error.instance, dict) else "{...}"
    hint = ""
    if error.validator == "type" and _looks_numeric(error.instance):
        hint = f" (write {_yaml_float(error.instance)}: YAML reads {error.instance} as text)"
    return f"config error: {_key(path)} = {value} is not allowed: must be {_allowed(error)}{hint}"


YAML_TEXT_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+$")


def _looks_numeric(value) -> bool:
    """YAML 1.1 reads `5e-6` (no dot in the mantissa) as a string; Python reads it as a number."""
    return isinstance(value, str) and bool(YAML_TEXT_NUMBER.match(value.strip()))


def _yaml_float(text: str) -> str:
    mantissa, exponent = text.strip().lower().split("e")
    if "." not in mantissa:
        mantissa += ".0"
    return f"{mantissa}e{exponent}"


def _whole_number_floats(config: dict, validator) -> None:
    """Accept a whole-number float where the schema wants an integer (200.0 -> 200), in place,
    so that wildcards, paths and params see the integer everywhere."""
    strict = validator.TYPE_CHECKER.redefine(
        "integer", lambda _checker, v: isinstance(v, int) and not isinstance(v, bool)
    )
    from jsonschema.validators import extend

    cls = extend(type(validator), type_checker=strict)
    for error in cls(validator.schema).iter_errors(config):
        v = error.instance
        if (
            error.validator == "type"
            and "integer" in str(error.validator_value)
            and (isinstance(v, float) and v.is_integer())
        ):
            *parents, last = error.absolute_path
            holder = config
            for part in parents:
                holder = holder[part]
            holder[last] = int(v)


def _preset_grid(config: dict) -> list[str]:
    """Narrow the preliminary grid, in place, to the preset's `stroke_angles_deg` (cost only:
    fewer cases, each one the grid's): each preset angle picks the grid's nearest, so that a
    study's own grid (e.g. 30-60 deg) is narrowed alike (to 30, 45 and 60 at demo), never
    refused."""
    angles = preset(config).get("stroke_angles_deg")
    if angles is None:
        return []
    grid = config["preliminary"]["stroke_angles_deg"]
    picked = {min(grid, key=lambda g: (abs(g - a), g)) for a in angles}
    config["preliminary"]["stroke_angles_deg"] = [g for g in grid if g in picked]
    return []


def _range_checks(config: dict) -> list[str]:
    """Checks a JSON schema cannot express (sievedem.config_checks); one line each."""
    from sievedem import config_checks
    from sievedem.geometry.plates import layout_problems

    return config_checks.problems(config) + layout_problems(config["geometry"])


def validate_config(config: dict, schema_path: str | Path) -> dict:
    """Validate `config` in place (defaults filled) or raise ConfigError, one line per problem."""
    from jsonschema.validators import validator_for

    schema = yaml.load(Path(schema_path).read_text(), Loader=_YAML_LOADER)
    validator = _filling_defaults(validator_for(schema))(schema)
    _whole_number_floats(config, validator)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    problems = (
        non_finite(config)  # before the ranges: NaN passes every range check
        or [format_error(e) for e in errors]
        or _preset_grid(config)
        or _range_checks(config)
    )
    if problems:
        raise ConfigError("\n".join(problems))
    return config


class _UniqueKeyLoader(_YAML_LOADER):
    """A YAML loader that refuses a mapping with a key twice (YAML keeps the later, silently)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} given twice in one mapping", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


# top-level config keys renamed since an archive was made: read there under today's name
RENAMED_KEYS = {"irregular_probability": "passing_monte_carlo"}  # renamed in 64353d8


def todays_keys(mapping: dict, schema_path) -> tuple[dict, list[str]]:
    """`mapping` under today's top-level key names (RENAMED_KEYS), without the keys today's
    schema does not know (removed since an archive was made), and their names: a case rerun
    from it shows by its input hash whether a left-out key mattered."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    renamed = {RENAMED_KEYS.get(key, key): value for key, value in mapping.items()}
    known = {key: value for key, value in renamed.items() if key in schema["properties"]}
    return known, sorted(set(renamed) - set(known))


def file_problem(path) -> str | None:
    """One line naming a config file that does not parse, or gives a key twice, with the line
    and column of the problem (Snakemake's own message names neither); None when it parses."""
    try:
        if Path(path).is_dir():
            return f"config error: {path} is a folder, not a config file"
        yaml.load(Path(path).read_text(), Loader=_UniqueKeyLoader)
    except FileNotFoundError:
        return f"config error: {path}: no such file"
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        return f"config error: {path}{where}: not valid YAML ({what})"
    return None


def non_finite(value, path=()) -> list[str]:
    """One line per NaN or infinite number anywhere in `value` (a config, or any part of it)."""
    if isinstance(value, dict):
        return [line for k, v in value.items() for line in non_finite(v, (*path, k))]
    if isinstance(value, list | tuple):
        return [line for i, v in enumerate(value) for line in non_finite(v, (*path, i))]
    if isinstance(value, float) and not math.isfinite(value):
        return [f"config error: {_key(path)} = {value} is not allowed: must be a finite number"]
    return []


def _filling_defaults(validator_class):
    """`validator_class` that also sets each missing property that has a schema `default`, as
    snakemake.utils.validate(set_default=True) does (one pass; the schema read once)."""
    check_properties = validator_class.VALIDATORS["properties"]

    def properties(validator, props, instance, schema):
        if isinstance(instance, dict):
            for name, sub in props.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(name, sub["default"])
        yield from check_properties(validator, props, instance, schema)

    from jsonschema.validators import extend

    return extend(validator_class, {"properties": properties})
