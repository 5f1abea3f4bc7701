#!/usr/bin/env python3
"""Rebuild the package's embedded dataset from a folder in the public layout.

    python scripts/pack_dataset.py ../shared/data/carriage
    python scripts/pack_dataset.py path/to/pair_during_collaborative_carriage/src/Data/Human

writes drake_carry/resources/carriage/carriage.zip (see drake_carry/study/packing.py).
"""

import argparse
import sys
from pathlib import Path

from drake_carry.errors import BadInput
from drake_carry.study.packing import pack

ARCHIVE = (Path(__file__).resolve().parents[1] / "drake_carry" / "resources" / "carriage"
           / "carriage.zip")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="a dataset folder in the public layout")
    parser.add_argument("--out", default=str(ARCHIVE), help=f"the archive (default {ARCHIVE})")
    args = parser.parse_args()
    try:
        size = pack(args.folder, args.out)
    except BadInput as error:
        print(f"pack_dataset: error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {args.out} ({size / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
