"""Reading a config file: YAML (a key given twice refused) or JSON, the schema's check, and the words of its refusal.

Every message names the file it came from, the line and the key, so that a
user finds the offending value at once (:doc:`/guide/scans`).
"""

from __future__ import annotations

import copy
import functools
import re
from pathlib import Path

import yaml


class ConfigError(ValueError):
    """A run's config is invalid; the message names the file, the key and the reason."""


def config_schema(path) -> dict:
    """The schema at ``path`` (``config/schema.yaml``) as a mapping, read once per process while the file is unchanged.

    Every run of a call is checked against it and ordered by it: read each
    time, the file takes longer than the check. The mapping is shared: do
    not change it.
    """
    return _schema_and_validator(*_file_state(path))[0]


def validate_config(config: dict, schema) -> None:
    """Check ``config`` against the schema file ``schema``, filling the defaults it gives in place, as Snakemake does.

    The check of ``snakemake.utils.validate`` (JSON Schema 2020-12, a
    default set wherever a mapping lacks the key, before its properties are
    checked), with the schema read once (:func:`config_schema`); each
    default is a copy, so that a change to the config never reaches the
    schema.

    Raises
    ------
    jsonschema.ValidationError
        The first refusal (:func:`describe_schema_error` words it).
    """
    _schema_and_validator(*_file_state(schema))[1].validate(config)


def _file_state(path) -> tuple[str, int, int]:
    """A file's absolute path, modification time and size: what names its content for a cache."""
    path = Path(path).resolve()
    stat = path.stat()
    return str(path), stat.st_mtime_ns, stat.st_size


@functools.lru_cache(maxsize=8)
def _schema_and_validator(path: str, mtime_ns: int, size: int):
    """The schema file ``path`` parsed, and its validator that fills defaults (as ``snakemake.utils.validate``)."""
    import jsonschema
    from referencing import Registry, Resource

    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    schema = yaml.load(Path(path).read_text(encoding="utf-8"), Loader=loader)
    checked = {**schema, "$id": Path(path).as_uri()}  # relative references resolve beside the file
    registry = Registry().with_resource(uri=path, resource=Resource.from_contents(checked))
    properties = jsonschema.Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, properties_schema, instance, subschema):
        for name, property_schema in properties_schema.items():
            if "default" in property_schema:
                instance.setdefault(name, copy.deepcopy(property_schema["default"]))
        yield from properties(validator, properties_schema, instance, subschema)

    with_defaults = jsonschema.validators.extend(jsonschema.Draft202012Validator, {"properties": set_defaults})
    return schema, with_defaults(checked, registry=registry)


def _description_along(schema: dict, schema_path) -> str:
    """The innermost ``description`` on the way down the schema to the failing keyword."""
    found, node = "", schema
    for step in schema_path:
        if not isinstance(node, (dict, list)):
            break
        node = node[step] if isinstance(node, list) else node.get(step, {})
        if isinstance(node, dict) and isinstance(node.get("description"), str):
            found = node["description"].strip()
    return found


def describe_schema_error(error: Exception, schema: dict) -> tuple[tuple, str]:
    """(key path, 'key.path = value: reason (what the key is)') from a jsonschema error, or one in Snakemake's wrapper."""
    import jsonschema

    # Snakemake formats the jsonschema error into its own message; the
    # original survives as the exception's context.
    found = [error]
    while found:
        candidate = found.pop(0)
        found.extend(e for e in (candidate.__cause__, candidate.__context__) if e is not None)
        if isinstance(candidate, jsonschema.ValidationError):
            path = ".".join(str(p) for p in candidate.absolute_path) or "(top level)"
            about = _description_along(schema, candidate.absolute_schema_path)
            about = f" ({about})" if about else ""
            keys = tuple(candidate.absolute_path)
            if candidate.validator == "additionalProperties":
                return keys, f"{path}: {candidate.message}{about}"
            if "propertyNames" in candidate.absolute_schema_path:  # the instance is a key of the mapping at path
                return keys, f"{path}: key {candidate.instance!r}: {candidate.message}{about}"
            hint = _number_as_string_hint(candidate)
            return keys, f"{path} = {candidate.instance!r}: {candidate.message}{hint}{about}"
    return (), str(error)


#: A number as a user writes it: what a string refused as "not of type 'number'" may have meant.
_NUMBER_TEXT = re.compile(r"(?P<mantissa>[-+]?(\d+\.?\d*|\.\d+))(?:[eE](?P<exponent>[-+]?\d+))?")


def _number_as_string_hint(error) -> str:
    """Why a number in the config reached the schema as a string, and how to write it; "" if that is not the case.

    PyYAML follows YAML 1.1, whose floats need a dot in the mantissa and a
    sign in the exponent: ``1.0e300`` and ``1e-5`` are strings there, while
    ``1.0e+300`` and ``1.0e-5`` are numbers.
    """
    wanted = error.validator_value if isinstance(error.validator_value, list) else [error.validator_value]
    text = error.instance
    if error.validator != "type" or not {"number", "integer"} & set(wanted) or not isinstance(text, str):
        return ""
    match = _NUMBER_TEXT.fullmatch(text.strip())
    if match is None:
        return ""
    if match["exponent"] is None:
        return " (a number in quotes is a string: write it without them)"
    mantissa = match["mantissa"] if "." in match["mantissa"] else f"{match['mantissa']}.0"
    exponent = match["exponent"] if match["exponent"][0] in "+-" else f"+{match['exponent']}"
    return (
        f" (YAML reads {text} as a string: it needs the form {mantissa}e{exponent}, with a dot and a signed exponent)"
    )


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping (PyYAML keeps the last one, silently)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":  # `<<: *base` overrides by design
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    first = seen.setdefault(key, key_node.start_mark)
                except TypeError:  # an unhashable key: PyYAML refuses it itself
                    continue
                if first is not key_node.start_mark:
                    raise yaml.constructor.ConstructorError(
                        None,
                        None,
                        f"key {key!r} is given twice in one mapping (first at line {first.line + 1}); "
                        "only one of them can hold",
                        key_node.start_mark,
                    )
        return super().construct_mapping(node, deep)


def _duplicate_free_json(path: Path, source: str):
    """A JSON --configfile, a key given twice in one object refused naming ``source``."""
    import json

    def pairs(items):
        keys = [key for key, _ in items]
        twice = next((key for key in keys if keys.count(key) > 1), None)
        if twice is not None:
            raise ConfigError(f"{source}: key {twice!r} is given twice in one object; only one of them can hold")
        return dict(items)

    try:
        return json.loads(path.read_text(), object_pairs_hook=pairs)
    except json.JSONDecodeError as error:
        raise ConfigError(f"{source}: line {error.lineno}, column {error.colno}: not valid JSON: {error.msg}") from None


def load_config_file(path, source: str | None = None):
    """A config file's content (YAML, or JSON by its suffix); any error, a key given twice included, names the file.

    Parameters
    ----------
    path : path
        The file.
    source : str, optional
        How messages name it (default: the path as given).
    """
    path = Path(path)
    source = str(path) if source is None else source
    if path.suffix.lower() == ".json":
        return _duplicate_free_json(path, source)
    return load_yaml(path, source)


def load_yaml(path: Path, source: str):
    """Parse a YAML file; a syntax error names ``source``, the line and the column."""
    try:
        return yaml.load(path.read_text(), Loader=_UniqueKeyLoader)  # a SafeLoader
    except OSError as error:
        raise ConfigError(f"{source}: cannot be read ({error.strerror or error})") from None
    except UnicodeDecodeError as error:
        raise ConfigError(f"{source}: not text (byte {error.start} is not UTF-8)") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        if mark is None:
            raise ConfigError(f"{source}: not valid YAML: {error}") from None
        problem = getattr(error, "problem", None) or "syntax error"
        # The context (e.g. the flow sequence left open) often starts lines
        # above the problem: name where.
        context, context_mark = getattr(error, "context", None), getattr(error, "context_mark", None)
        if context and context_mark is not None:
            context = f" ({context} at line {context_mark.line + 1}, column {context_mark.column + 1})"
        else:
            context = f" ({context})" if context else ""
        raise ConfigError(
            f"{source}: line {mark.line + 1}, column {mark.column + 1}: not valid YAML: {problem}{context}"
        ) from None
