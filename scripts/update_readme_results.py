#!/usr/bin/env python3
"""Rewrite the README's Results table from the numbers of a full report run.

    drake-carry report --out docs/results && python scripts/update_readme_results.py
"""

import argparse
import json
import sys
from pathlib import Path

from drake_carry.files import atomic_write
from drake_carry.report.results_table import replace_block

REPO = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report", default=str(REPO / "docs" / "results" / "report.json"))
    parser.add_argument("--readme", default=str(REPO / "README.md"))
    args = parser.parse_args()
    summary = json.loads(Path(args.report).read_text())
    if summary["quick"]:
        print("update_readme_results: error: a --quick report lacks the simulations",
              file=sys.stderr)
        return 2
    text = replace_block(Path(args.readme).read_text(), summary["sections"])
    with atomic_write(args.readme) as stream:
        stream.write(text)
    print(f"updated the Results table of {args.readme} from {args.report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
