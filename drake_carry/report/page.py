"""The pieces every report section shares: its result, its inputs, Markdown tables."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from drake_carry.study.data import Dataset
from drake_carry.sweep.engine import Engine, SerialEngine


@dataclass
class Section:
    """A piece of Markdown and the headline numbers it computed."""

    markdown: str
    numbers: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ReportContext:
    """What every section may read: the data, where figures go, the reduced mode, extra
    weight files to compare beside the paper's and the shipped fits, and the engine the
    sections' independent runs go to."""

    data: Dataset
    out: Path
    quick: bool
    extra_weights: tuple[str, ...] = ()
    engine: Engine = field(default_factory=SerialEngine)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence]) -> str:
    """A Markdown table; floats with three decimals."""
    def cell(value) -> str:
        return f"{value:.3f}" if isinstance(value, (float, np.floating)) else str(value)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def plus_minus(mean: float, std: float, digits: int = 3) -> str:
    """`mean ± std` with `digits` decimals."""
    return f"{mean:.{digits}f} ± {std:.{digits}f}"
