"""The IOC evaluation log: one CSV line per outer evaluation, flushed as it is written.

Line 1 is `# drake-carry ioc <config JSON>` (what makes a run: data, criterion, seed,
search method, start point, discretisation); line 2 the header; then one row per
evaluation. A run resumes from a log only if its config is identical and every row
parses; a truncated last line, a wrong header or non-numbers are refused (`BadInput`)
rather than mixed in. Numbers are written with 17 significant digits, so weights and
criteria read back are bit-identical.
"""

from __future__ import annotations

import json
import math
import os
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import IO

from drake_carry.errors import BadInput
from drake_carry.table_model.weights import WEIGHT_NAMES

MAGIC = "# drake-carry ioc "
WEIGHT_COLUMNS = tuple(name.split()[0] for name in WEIGHT_NAMES)  # a0 .. g6, r0, r1, kappa, lr
COLUMNS = ("fold", "evaluation", "criterion", *WEIGHT_COLUMNS, "d_xy_mean", "d_theta_mean",
           "d_xy_time_mean", "duration_abs_error_mean", "failures", "inner_iterations",
           "wall_s")
INTEGER_COLUMNS = ("evaluation", "failures", "inner_iterations")
FINITE_COLUMNS = ("criterion", *WEIGHT_COLUMNS)  # the means may be NaN if solves failed


@dataclass(frozen=True)
class LoggedEvaluation:
    """One row of the log."""

    fold: str
    evaluation: int
    criterion: float
    weights: tuple[float, ...]  # the 16 weights a0..g6, the rests r0, r1, kappa, lambda
    d_xy_mean: float
    d_theta_mean: float
    d_xy_time_mean: float
    duration_abs_error_mean: float
    failures: int
    inner_iterations: int
    wall_s: float

    def line(self) -> str:
        values = [self.fold, str(self.evaluation), _number(self.criterion),
                  *(_number(w) for w in self.weights), _number(self.d_xy_mean),
                  _number(self.d_theta_mean), _number(self.d_xy_time_mean),
                  _number(self.duration_abs_error_mean), str(self.failures),
                  str(self.inner_iterations), _number(self.wall_s)]
        return ",".join(values) + "\n"


def _number(value: float) -> str:
    return f"{value:.17g}"


def _parse_row(fields: list[str], where: str) -> LoggedEvaluation:
    if len(fields) != len(COLUMNS):
        raise BadInput(f"{where}: {len(fields)} fields, expected {len(COLUMNS)}")
    named = dict(zip(COLUMNS, fields))
    values: dict = {}
    for key, text in named.items():
        if key == "fold":
            if not text:
                raise BadInput(f"{where}: empty fold")
            continue
        try:
            values[key] = int(text) if key in INTEGER_COLUMNS else float(text)
        except ValueError:
            raise BadInput(f"{where}: column '{key}' is not a number: {text!r}") from None
        if key in FINITE_COLUMNS and not math.isfinite(values[key]):
            raise BadInput(f"{where}: column '{key}' is not finite: {text!r}")
    return LoggedEvaluation(
        fold=named["fold"], evaluation=values["evaluation"], criterion=values["criterion"],
        weights=tuple(values[k] for k in WEIGHT_COLUMNS), d_xy_mean=values["d_xy_mean"],
        d_theta_mean=values["d_theta_mean"], d_xy_time_mean=values["d_xy_time_mean"],
        duration_abs_error_mean=values["duration_abs_error_mean"],
        failures=values["failures"], inner_iterations=values["inner_iterations"],
        wall_s=values["wall_s"])


def read_log(path: Path, config: dict) -> list[LoggedEvaluation]:
    """The rows of an existing log written by a run with this `config`; BadInput otherwise."""
    try:
        text = path.read_text()
    except OSError as error:
        raise BadInput(f"--resume: cannot read {path} ({error.strerror})") from None
    except UnicodeDecodeError:
        raise BadInput(f"--resume: {path} is not a text file") from None
    if text and not text.endswith("\n"):
        raise BadInput(f"--resume: {path}: the last line is truncated (no newline)")
    lines = text.splitlines()
    if not lines or not lines[0].startswith(MAGIC):
        raise BadInput(f"--resume: {path} is not a drake-carry ioc log (line 1)")
    try:
        logged_config = json.loads(lines[0][len(MAGIC):])
    except json.JSONDecodeError:
        raise BadInput(f"--resume: {path}: line 1 holds no valid config JSON") from None
    if logged_config != config:
        keys = sorted(k for k in set(config) | set(logged_config)
                      if config.get(k) != logged_config.get(k))
        raise BadInput(f"--resume: {path} was written by a different run "
                       f"(differs in: {', '.join(keys)})")
    if len(lines) < 2 or lines[1] != ",".join(COLUMNS):
        raise BadInput(f"--resume: {path}: line 2 is not the expected header")
    rows = [_parse_row(line.split(","), f"--resume: {path}: line {number}")
            for number, line in enumerate(lines[2:], start=3)]
    counts: dict[str, int] = {}
    for number, row in enumerate(rows, start=3):
        if row.evaluation != counts.get(row.fold, 0):
            raise BadInput(f"--resume: {path}: line {number}: evaluation {row.evaluation} of "
                           f"fold {row.fold} out of sequence")
        counts[row.fold] = row.evaluation + 1
    return rows


class EvaluationLog:
    """Appends rows to the CSV log; with `resume`, first reads and checks the rows there."""

    def __init__(self, path: str | os.PathLike | None, config: dict, resume: bool) -> None:
        self.path = Path(path) if path is not None else None
        self.rows: list[LoggedEvaluation] = []
        self._stream: IO | None = None
        self._lock = threading.Lock()  # folds may append from several threads
        if self.path is None:
            if resume:
                raise BadInput("--resume needs --out (the evaluation log to continue)")
            return
        if resume:
            self.rows = read_log(self.path, config)
            self._stream = open(self.path, "a", buffering=1)
        elif self.path.exists():
            raise BadInput(f"--out: {self.path} exists; pass --resume to continue it, "
                           "or remove it")
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._stream = open(self.path, "w", buffering=1)
            self._stream.write(MAGIC + json.dumps(config, sort_keys=True) + "\n")
            self._stream.write(",".join(COLUMNS) + "\n")

    def previous(self, fold: str) -> list[LoggedEvaluation]:
        """The rows logged for `fold`, in order."""
        return [row for row in self.rows if row.fold == fold]

    def append(self, row: LoggedEvaluation) -> None:
        """One complete line per write, line-buffered: an interrupt never splits a row."""
        with self._lock:
            self.rows.append(row)
            if self._stream is not None:
                self._stream.write(row.line())

    def close(self) -> None:
        with self._lock:
            if self._stream is not None:
                self._stream.close()
                self._stream = None

    def __enter__(self) -> "EvaluationLog":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()
