"""Run every benchmark in this folder (`bench_*.py`, each with a `main()`), in name order."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path


def main() -> None:
    for path in sorted(Path(__file__).parent.glob("bench_*.py")):
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        print(f"== {path.stem}")
        module.main([])
        sys.stdout.flush()


if __name__ == "__main__":
    main()
