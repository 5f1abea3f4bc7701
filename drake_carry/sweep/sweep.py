"""A sweep: run specs mapped to result rows by an engine, written as they arrive, resumable.

`run_sweep(function, specs, engine, out)` calls `function(spec) -> dict` (a report) for
every spec whose key is not already in the `out` file from this code (a row's
`version`, `code_version`: a row an earlier version of the code computed is run again,
the new row appended after it), on the engine; each result becomes a row
(`rows.RowFile`) written as soon as it arrives. A run that raises becomes
a row with its `error` text (its type and message, one line) and no metrics: the sweep
goes on. The rows come back in spec order, those of earlier runs read from the file.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from tqdm import tqdm

from drake_carry.sweep.code_version import code_version
from drake_carry.sweep.engine import Engine
from drake_carry.sweep.rows import ERROR, KEY, RUN, VERSION, RowFile, RunSpec, flatten

RunFunction = Callable[[RunSpec], dict]


@dataclass(frozen=True)
class SweepResult:
    """One row per spec, in spec order, and how many of them this call computed (the
    others were in the file already)."""

    rows: list[dict[str, Any]]
    computed: int


def _guarded(function: RunFunction, spec: RunSpec) -> tuple[dict, str, str]:
    """`function(spec)` flattened, or the error it raised; and this worker's code version."""
    version = code_version()
    try:
        return flatten(function(spec)), "", version
    except Exception as error:  # a failed run is a row, not a lost sweep
        return {}, f"{type(error).__name__}: {' '.join(str(error).splitlines())}", version


def result_row(spec: RunSpec, metrics: dict, error: str, version: str) -> dict[str, Any]:
    """A row: key, run, settings, metrics (a metric named as a setting is left out),
    error, version."""
    settings = flatten(dict(spec.overrides))
    fixed = {KEY: spec.key, RUN: spec.name, **settings}
    return {**fixed, **{k: v for k, v in metrics.items() if k not in fixed and
                        k not in (ERROR, VERSION)}, ERROR: error, VERSION: version}


def run_sweep(function: RunFunction, specs: Sequence[RunSpec], engine: Engine,
              out: str | os.PathLike | None = None, progress: bool = False,
              description: str = "sweep") -> SweepResult:
    """One row per spec, in spec order; with `out`, the rows are appended to that CSV as
    they arrive and specs whose key is already there, computed by this code, are not run
    again. `progress`: a bar of runs done / total with the time left, on stderr."""
    file = RowFile(out) if out is not None else None
    done = file.by_key(code_version()) if file is not None else {}
    rows = [done.get(spec.key) for spec in specs]
    todo = [i for i, row in enumerate(rows) if row is None]
    bar = tqdm(total=len(specs), initial=len(specs) - len(todo), desc=description,
               unit="run", disable=not progress, dynamic_ncols=True)

    def arrived(index: int, outcome: tuple[dict, str, str]) -> None:
        spec_index = todo[index]
        rows[spec_index] = result_row(specs[spec_index], *outcome)
        if file is not None:
            file.append(rows[spec_index])
        bar.update(1)

    try:
        engine.map(functools.partial(_guarded, function), [specs[i] for i in todo], arrived)
    finally:
        bar.close()
        if file is not None:
            file.close()
    return SweepResult(rows, len(todo))
