"""Runs every benchmark module (`bench_*.py` with a `main(argv)`) in this folder, in order,
with default arguments: `run.py [name ...]` runs only the named ones (e.g. `walk`)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(selected: list[str]) -> None:
    sys.path.insert(0, str(HERE))
    for path in sorted(HERE.glob("bench_*.py")):
        name = path.stem
        if selected and name.removeprefix("bench_") not in selected:
            continue
        print(f"\n=== {name} ===", flush=True)
        importlib.import_module(name).main([])


if __name__ == "__main__":
    main(sys.argv[1:])
