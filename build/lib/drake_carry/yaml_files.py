"""Typed YAML settings: the package's own files (through `importlib.resources`) and users'.

Everything goes through Drake's `yaml_load_typed` into dataclasses. A user's file may
give only some fields: it is loaded over the defaults. An unknown key or a value of the
wrong type raises `BadInput` naming the file and the key (`partner.max_force_n`).
"""

from __future__ import annotations

import dataclasses
import os
import typing
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar

import yaml  # a dependency of drake
from pydrake.common.yaml import yaml_load_typed

from drake_carry.errors import BadInput

T = TypeVar("T")


def resource_text(package: str, name: str) -> str:
    """A file shipped in a package of drake_carry (`drake_carry.diagrams`, say)."""
    return resources.files(package).joinpath(name).read_text()


def user_text(path: str | os.PathLike, what: str) -> str:
    """A user's YAML file; `BadInput` if it cannot be read."""
    try:
        return Path(path).read_text()
    except OSError as error:
        raise BadInput(f"{what} {path}: cannot read ({error.strerror})") from None


def _bad_key(schema: type, mapping: Any, prefix: str = "") -> str | None:
    """The first key of `mapping` that `schema` rejects, with the reason, or None."""
    if not isinstance(mapping, dict):
        return (f"'{prefix.rstrip('.')}' must be a mapping of settings" if prefix
                else "expected a mapping of settings (key: value)")
    hints = typing.get_type_hints(schema)
    known = {field.name for field in dataclasses.fields(schema)}
    for key, value in mapping.items():
        where = f"{prefix}{key}"
        if key not in known:
            return f"unknown key '{where}' (known: {', '.join(sorted(known))})"
        if dataclasses.is_dataclass(hints[key]) and isinstance(value, dict):
            inner = _bad_key(hints[key], value, f"{where}.")
            if inner:
                return inner
            continue
        try:
            yaml_load_typed(schema=schema, data=yaml.safe_dump({key: value}))
        except (RuntimeError, TypeError, ValueError) as error:
            return f"'{where}' has the wrong type ({error})"
    return None


def load_typed(schema: type[T], text: str, where: str, child_name: str | None = None,
               defaults: T | None = None) -> T:
    """`text` (YAML) loaded into `schema`, over `defaults` if given; `where` names the
    file in messages."""
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise BadInput(f"{where}: not valid YAML ({error})") from None
    if child_name is not None:
        if not isinstance(document, dict) or child_name not in document:
            raise BadInput(f"{where}: no '{child_name}' section")
        document = document[child_name]
    if document is None:  # an empty file changes nothing
        return dataclasses.replace(defaults) if defaults is not None else schema()
    reason = _bad_key(schema, document)
    if reason:
        raise BadInput(f"{where}: {reason}")
    try:
        return yaml_load_typed(schema=schema, data=yaml.safe_dump(document), defaults=defaults)
    except (RuntimeError, TypeError, ValueError) as error:
        raise BadInput(f"{where}: {error}") from None
