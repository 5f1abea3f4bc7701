"""Sweep results as a CSV file of rows, appended as runs finish and read back to resume.

A row is one run: its spec's `key`, its name (`run`), its settings (the spec's overrides,
dotted names), its metrics (a report flattened to dotted names), its `error` (empty if it
succeeded) and the `version` of the package that computed it. Each row is one line,
written with one `write` and flushed: an interrupted sweep leaves complete rows, and a
last line without its newline (the process killed inside that write) is cut off when
the file is opened again. Cells hold no newline (they are folded into spaces), lists
are JSON, floats as their shortest exact text (read back bit-identical). A
metric column first seen after the header was written makes the file be rewritten
(atomically) with the wider header.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Mapping

from drake_carry.errors import BadInput
from drake_carry.files import atomic_write

KEY, RUN, ERROR, VERSION = "key", "run", "error", "version"


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: a command or scenario `name` and the settings it overrides
    (`{"partner.max_force_n": 30.0}`), plain data."""

    name: str
    overrides: Mapping[str, Any] = field(default_factory=dict)

    @property
    def key(self) -> str:
        """A digest of the name and overrides: the same run has the same key anywhere."""
        text = json.dumps([self.name, dict(self.overrides)], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def flatten(mapping: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mappings as dotted keys (`{"a": {"b": 1}}` -> `{"a.b": 1}`)."""
    flat: dict[str, Any] = {}
    for key, value in mapping.items():
        if isinstance(value, Mapping):
            flat.update(flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(float(value))
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        value = json.dumps(value)
    text = str(value)
    return " ".join(text.split()) if "\n" in text else text


def parse_cell(text: str) -> Any:
    """A cell read back: None if empty, else an int, a float, a bool or the text."""
    if text == "":
        return None
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _line(cells: list[str]) -> str:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(cells)
    return buffer.getvalue()


class RowFile:
    """The rows of a sweep's CSV file (created on the first row), appended one by one."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(path)
        self.columns: list[str] = []
        self.rows: list[dict[str, str]] = []
        self._stream: IO | None = None
        if self.path.exists():
            self._load()

    def _load(self) -> None:
        try:
            text = self.path.read_text()
        except (OSError, UnicodeDecodeError) as error:
            raise BadInput(f"--out {self.path}: cannot read ({error})") from None
        if text and not text.endswith("\n"):  # a row cut by an interruption: drop it
            text = text[:text.rfind("\n") + 1]
            with open(self.path, "r+") as stream:
                stream.truncate(len(text.encode()))
        reader = csv.reader(io.StringIO(text))
        self.columns = next(reader, [])
        if self.columns and (self.columns[0] != KEY or ERROR not in self.columns):
            raise BadInput(f"--out {self.path}: not a drake-carry sweep file (line 1 is not "
                           f"a header starting with '{KEY}')")
        for number, cells in enumerate(reader, start=2):
            if len(cells) != len(self.columns):
                raise BadInput(f"--out {self.path}: line {number} has {len(cells)} cells, "
                               f"the header {len(self.columns)}")
            self.rows.append(dict(zip(self.columns, cells)))

    def by_key(self, version: str | None = None) -> dict[str, dict[str, Any]]:
        """The rows already in the file by key (of several, the last), their cells
        parsed; with `version`, only the rows of that version."""
        return {row[KEY]: {k: parse_cell(v) for k, v in row.items()} for row in self.rows
                if version is None or row.get(VERSION) == version}

    def append(self, row: Mapping[str, Any]) -> None:
        """Write one row (its keys are columns) as one complete line, flushed."""
        cells = {name: _cell(value) for name, value in row.items()}
        new = [name for name in cells if name not in self.columns]
        self.rows.append(cells)
        if new:
            self.columns += new
            self._rewrite()
        else:
            if self._stream is None:
                self._stream = open(self.path, "a")
            self._stream.write(_line([cells.get(name, "") for name in self.columns]))
            self._stream.flush()

    def _rewrite(self) -> None:
        self.close()
        with atomic_write(self.path) as stream:
            stream.write(_line(self.columns))
            for cells in self.rows:
                stream.write(_line([cells.get(name, "") for name in self.columns]))
        self._stream = open(self.path, "a")

    def close(self) -> None:
        if self._stream is not None:
            self._stream.close()
            self._stream = None
